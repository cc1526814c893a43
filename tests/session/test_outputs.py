"""Nothing lost: every output of `exmor run` is checked before the robot moves, a disk
that fills during the run leaves whole rows and a message saying how many, a bundle that
fails after the run loses neither the result nor the log, and every file keeps the
user's umask. Real processes, real files and real kernel failures: /dev/full, a file size
limit (RLIMIT_FSIZE, with SIGXFSZ ignored the write fails with EFBIG) and /sys, which
not even root may write in."""

from __future__ import annotations

import csv
import json
import os
import resource
import signal
import stat
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from exmor.session.runlog import COLUMNS
from tests.conftest import ROOT, WORLDS

QUICK = ("--ideal", "--max-time", "3")


def exmor(*args: str, size_limit: int | None = None, umask: int | None = None,
          env: dict[str, str] | None = None, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    def limits() -> None:
        if umask is not None:
            os.umask(umask)
        if size_limit is not None:
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # EFBIG instead of a kill
            resource.setrlimit(resource.RLIMIT_FSIZE, (size_limit, size_limit))

    return subprocess.run([sys.executable, "-m", "exmor", *args], capture_output=True,
                          text=True, cwd=cwd, preexec_fn=limits, timeout=300,
                          env={**os.environ, **(env or {})})


def whole_rows(path: Path) -> list[list[str]]:
    """The rows of a run log, each checked to be whole: every field, and a line end."""
    data = path.read_bytes()
    assert data.endswith(b"\r\n"), data[-80:]
    rows = list(csv.reader(data.decode("utf-8").splitlines()))
    assert rows[0] == COLUMNS
    assert all(len(row) == len(COLUMNS) for row in rows)
    return rows[1:]


# -- every output place checked before the run ------------------------------------------


def test_a_log_named_json_would_be_overwritten_by_its_sidecar_and_is_refused(tmp_path):
    out = exmor("run", *QUICK, "--log", str(tmp_path / "out.json"))
    assert out.returncode == 2
    assert out.stderr == (f"exmor run: --log {tmp_path / 'out.json'}: its JSON sidecar "
                          f"would be {tmp_path / 'out.json'} itself, one overwriting the "
                          "other; choose another name (name a run log .csv)\n")
    assert not (tmp_path / "out.json").exists()


def test_a_log_named_after_a_rule_file_does_not_replace_it(tmp_path):
    # `--log goal.rules`, typed for `--goal-controller goal.rules`: the run log replaced the
    # student's rule file; an older run log (or an empty file) is replaced as before
    rules = tmp_path / "goal.rules"
    rules.write_text("0: alpha>pos_small; v=0, phi=r_fast; v=fast, phi=0\n")
    out = exmor("run", *QUICK, "--log", str(rules))
    assert out.returncode == 2
    assert (f"exmor run: --log {rules}: is not a run log (it begins "
            "'0: alpha>pos_small; v=0, phi=r_fast; v=f') and would be replaced" in out.stderr)
    assert rules.read_text().startswith("0: alpha>pos_small")
    assert not rules.with_suffix(".json").exists()
    log = tmp_path / "run.csv"
    for _ in range(2):
        assert exmor("run", *QUICK, "--log", str(log)).returncode == 0
        assert whole_rows(log)
    log.write_text("")
    assert exmor("run", *QUICK, "--log", str(log)).returncode == 0
    assert whole_rows(log)


def test_two_options_naming_one_file_are_refused(tmp_path):
    out = exmor("run", *QUICK, "--log", str(tmp_path / "run.csv"), "--bundle",
                str(tmp_path / "run.json"))
    assert out.returncode == 2
    assert "are the same file: one would overwrite the other" in out.stderr
    assert f"--bundle {tmp_path / 'run.json'}" in out.stderr
    assert not (tmp_path / "run.csv").exists()


@pytest.mark.parametrize("option", ["--log", "--bundle", "--map-out"])
def test_a_bad_place_is_refused_before_the_run_naming_the_option_and_the_path(
        option, tmp_path):
    (tmp_path / "taken.png").mkdir()
    (tmp_path / "notes").write_text("a file, where a folder would be\n")
    log = tmp_path / "kept.csv"
    places = [(tmp_path / "taken.png", "is a folder, not a file"),
              (tmp_path / "notes" / "x.png", f"{tmp_path / 'notes'} is a file, not a folder"),
              (Path("/sys/exmor-test.png"), "the folder /sys cannot be written")]
    for target, problem in places:
        extra = ("--log", str(log)) if option != "--log" else ()
        out = exmor("run", "--level", "map", *QUICK, option, str(target), *extra)
        assert out.returncode == 2, out.stderr
        assert out.stderr.startswith(f"exmor run: {option} {target}"), out.stderr
        assert problem in out.stderr
        assert not log.exists()  # refused before the run: nothing was written


def test_every_output_creates_its_missing_folders_as_the_log_always_did(tmp_path):
    log, picture = tmp_path / "logs" / "a" / "run.csv", tmp_path / "maps" / "b" / "map.pgm"
    bundle = tmp_path / "bundles" / "c" / "x.zip"
    out = exmor("run", "--level", "map", *QUICK, "--log", str(log), "--map-out", str(picture),
                "--bundle", str(bundle))
    assert out.returncode == 0, out.stderr
    assert whole_rows(log) and picture.with_suffix(".yaml").exists()
    assert "run.csv" in zipfile.ZipFile(bundle).namelist()


# -- a disk that fills during the run ----------------------------------------------------


def test_a_log_on_a_full_device_is_refused_before_the_run(tmp_path):
    beside = Path("/dev/full.json")

    def state():
        return beside.stat().st_mtime_ns if beside.exists() else None

    before = state()
    out = exmor("run", *QUICK, "--log", "/dev/full")
    assert out.returncode == 2
    assert out.stderr == ("exmor run: /dev/full: cannot write the run log: No space left on "
                          "device\n")
    assert state() == before  # no sidecar was written beside the device either


def test_a_log_that_stops_growing_mid_run_keeps_its_whole_rows_and_says_how_many(tmp_path):
    log = tmp_path / "run.csv"
    out = exmor("run", "--ideal", "--max-time", "60", "--json", "--log", str(log),
                size_limit=40_000)
    assert out.returncode == 1, out.stderr
    assert "Traceback" not in out.stderr
    rows = whole_rows(log)
    said = (f"{log}: the file reached the largest size allowed after {len(rows)} rows; "
            "those rows are complete")
    assert f"exmor run: {said}" in out.stderr
    result = json.loads(out.stdout)
    assert result["outcome"] == "error" and said in result["message"]
    assert result["ticks"] > len(rows)  # the run went on to the next batch, then stopped
    assert result["sim_time"] < 60  # stopped there, not driven on unrecorded
    meta = json.loads(log.with_suffix(".json").read_text())
    assert meta["result"]["write_failures"][0].startswith(said)
    assert [int(row[0]) for row in rows] == list(range(len(rows)))


def test_a_sidecar_that_cannot_be_written_at_the_end_is_reported_on_stderr(tmp_path):
    """The sidecar grows when the result is added: a size limit between its first and
    its last size lets the CSV through and fails only the sidecar."""
    short = ("--ideal", "--max-time", "1")  # a CSV smaller than the sidecar
    first = exmor("run", *short, "--json", "--log", str(tmp_path / "a.csv"))
    assert first.returncode == 0, first.stderr
    meta = json.loads((tmp_path / "a.json").read_text())
    final = (tmp_path / "a.json").stat().st_size
    initial = len(json.dumps({**meta, "result": None}, indent=2)) + 1
    assert (tmp_path / "a.csv").stat().st_size < initial < final
    log = tmp_path / "b.csv"  # a name as long: the same sizes
    out = exmor("run", *short, "--json", "--log", str(log), size_limit=(initial + final) // 2)
    assert out.returncode == 1, out.stderr
    said = (f"{log.with_suffix('.json')}: the result could not be written: the file "
            "reached the largest size allowed")
    assert f"exmor run: {said}" in out.stderr and "Traceback" not in out.stderr
    assert json.loads(out.stdout)["write_failures"] == [said]
    assert len(whole_rows(log)) == json.loads(out.stdout)["ticks"]
    assert json.loads(log.with_suffix(".json").read_text())["result"] is None  # the old one


# -- a bundle that fails after the run ---------------------------------------------------


def test_a_run_that_ends_before_its_first_tick_replaces_no_earlier_output(tmp_path):
    # a wrong baud rate (the twin answering at 19200 only): the log went from 4 rows to
    # its header, and the sidecar, the map and the bundle were replaced as well
    outputs = ("--log", str(tmp_path / "saved.csv"), "--map-out", str(tmp_path / "m.png"),
               "--bundle", str(tmp_path / "b.zip"))
    first = exmor("run", "--level", "forward", *QUICK, *outputs)
    assert first.returncode == 0, first.stderr
    saved = {path.name: path.read_bytes() for path in tmp_path.iterdir()}
    assert sorted(saved) == ["b.zip", "m.png", "saved.csv", "saved.json"]
    failed = exmor("run", "--level", "forward", "--port", "ksim://?robot_baud=19200", *outputs)
    assert failed.returncode == 1 and "(0 ticks" in failed.stdout
    assert {path.name: path.read_bytes() for path in tmp_path.iterdir()} == saved  # no .part
    assert (f"exmor run: the run ended before its first tick; kept as they were: "
            f"{tmp_path / 'm.png'}, {tmp_path / 'saved.csv'}, {tmp_path / 'b.zip'}"
            ) in failed.stderr
    # a new log still records how the run failed
    new = exmor("run", "--port", "ksim://?robot_baud=19200", "--log", str(tmp_path / "new.csv"))
    assert whole_rows(tmp_path / "new.csv") == []
    result = json.loads((tmp_path / "new.json").read_text())["result"]
    assert new.returncode == 1 and "no reply" in result["message"]


def test_the_first_tick_puts_the_log_in_the_earlier_ones_place(tmp_path):
    log = tmp_path / "run.csv"
    assert exmor("run", *QUICK, "--max-time", "1", "--log", str(log)).returncode == 0
    earlier = len(whole_rows(log))
    out = exmor("run", *QUICK, "--log", str(log))
    assert out.returncode == 0 and len(whole_rows(log)) > 2 * earlier
    assert json.loads((tmp_path / "run.json").read_text())["result"]["ticks"] > 2 * earlier
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv", "run.json"]


def test_a_bundle_that_fails_after_the_run_keeps_the_result_and_the_log(tmp_path):
    free = tmp_path / "free.zip"
    first = exmor("run", "--level", "map", *QUICK, "--bundle", str(free))
    assert first.returncode == 0, first.stderr
    with zipfile.ZipFile(free) as archive:
        biggest_inside = max(info.file_size for info in archive.infolist())
    assert biggest_inside < free.stat().st_size
    state = tmp_path / "state"
    target = tmp_path / "out.zip"
    out = exmor("run", "--level", "map", *QUICK, "--json", "--bundle", str(target),
                size_limit=(biggest_inside + free.stat().st_size) // 2,
                env={"XDG_STATE_HOME": str(state)})
    assert out.returncode == 1, out.stderr
    assert "Traceback" not in out.stderr
    result = json.loads(out.stdout)  # printed all the same
    assert result["outcome"] == "time_limit"
    kept = sorted((state / "exmor" / "runs").glob("run-*.csv"))
    assert len(kept) == 1
    assert out.stderr == (f"exmor run: --bundle {target}: the bundle was not written: the "
                          "file reached the largest size allowed; the run log is kept as "
                          f"{kept[0]} (exmor replay shows it)\n")
    assert len(whole_rows(kept[0])) == result["ticks"]
    assert json.loads(kept[0].with_suffix(".json").read_text())["result"] == result
    assert not target.exists() and not list(tmp_path.glob(".out.zip.*"))


# -- the user's umask -------------------------------------------------------------------


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_every_file_a_run_writes_has_the_mode_the_umask_gives(umask, mode, tmp_path):
    out = exmor("run", "--level", "map", *QUICK, "--log", str(tmp_path / "run.csv"),
                "--map-out", str(tmp_path / "map.pgm"), "--bundle", str(tmp_path / "x.zip"),
                umask=umask)
    assert out.returncode == 0, out.stderr
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == ["map.pgm", "map.yaml", "run.csv", "run.json", "x.zip"]
    assert {name: oct(stat.S_IMODE((tmp_path / name).stat().st_mode)) for name in written} \
        == {name: oct(mode) for name in written}


def test_a_compare_report_and_its_csvs_have_the_umask_s_mode(tmp_path):
    out = exmor("compare", str(ROOT / "examples" / "rules" / "fig7a_turn_then_go.rules"),
                "--seeds", "1", "--ideal", "--goals", "300,-200", "--jobs", "1",
                "--csv", str(tmp_path / "t.csv"), "--report", str(tmp_path / "r.html"),
                umask=0o022)
    assert out.returncode == 0, out.stderr
    for name in ("t.csv", "t.summary.csv", "r.html"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == 0o644, name


# -- numbers from the command line --------------------------------------------------------


@pytest.mark.parametrize("args, option", [
    (["run", "--max-time", "nan"], "--max-time"),
    (["run", "--max-time", "inf"], "--max-time"),
    (["run", "--max-time", "1e999"], "--max-time"),
    (["run", "--level", "map", "--cell=-inf"], "--cell"),
    (["run", "--level", "map", "--cell", "-inf"], "--cell"),  # a value, not an option
    (["run", "--max-time", "-NaN"], "--max-time"),
    (["compare", "x.rules", "--goals", "-inf,0"], "--goals"),
    (["compare", "x.rules", "--max-time", "infinity"], "--max-time"),
    (["compare", "x.rules", "--goals", "1e999,0"], "--goals"),
    (["gui", "--run-for", "nan"], "--run-for"),
    (["replay", "run.csv", "--at", "nan"], "--at"),
])
def test_nan_and_infinity_are_refused_naming_the_option(args, option):
    out = exmor(*args)
    assert out.returncode == 2
    assert f"argument {option}:" in out.stderr and "finite" in out.stderr, out.stderr


@pytest.mark.parametrize("value", ["nan,3", "3,inf"])
def test_a_goal_and_calibration_distances_must_be_finite(value, tmp_path):
    goal = exmor("run", "--goal", value)
    assert goal.returncode == 2 and "must be finite" in goal.stderr
    distances = exmor("calibrate", "--out", str(tmp_path / "p.toml"), "--distances",
                      f"5,{value}")
    assert distances.returncode == 2
    assert "exmor calibrate: --distances: distances must be finite" in distances.stderr


def test_map_options_for_a_run_that_builds_no_map_are_refused_and_explore_takes_them():
    # --cell and --map-sensors were ignored without a word: by a goal run, which builds no
    # map, and by an exploration, which built its map from the options file alone
    done = exmor("run", "--goal", "100,0", "--cell", "10", "--map-sensors", "abc")
    assert done.returncode == 2
    assert done.stderr.strip() == ("exmor run: --map-sensors, --cell say how the map is built, "
                                   "but this run builds none (level goal): add --map METHOD, "
                                   "or run the map or explore level")
    explored = exmor("run", "--level", "explore", "--cell", "10", "--max-time", "3", "--json")
    assert explored.returncode == 0, explored.stderr
    assert json.loads(explored.stdout)["map"]["cell"] == 10


@pytest.mark.parametrize(("option", "value", "message"), [
    ("--cell", "0", "--cell: the cell size must be 0.5..100 mm, got 0"),
    ("--map-sensors", "0,8", "--map-sensors: the sensors are 0..7, got 0,8")])
def test_a_map_option_out_of_range_is_refused_naming_it(option, value, message):
    # "the cell size must be 0.5..100 mm, got 0" named no option
    out = exmor("run", "--map", "elfes", option, value, "--max-time", "0.1")
    assert out.returncode == 2 and out.stderr == f"exmor run: {message}\n"


def test_calibration_distances_that_are_not_numbers_are_named(tmp_path):
    done = exmor("calibrate", "--out", str(tmp_path / "p.toml"), "--distances", "10,20mm,30")
    assert done.returncode == 2 and not (tmp_path / "p.toml").exists()
    assert done.stderr.strip() == ("exmor calibrate: --distances: '20mm' is not a number (give "
                                   "distances in mm, comma-separated, like 10,20,30)")


@pytest.mark.parametrize("args", [("run", "--log", "-", *QUICK),
                                  ("compare", "examples/rules/fig7a_turn_then_go.rules",
                                   "--seeds", "1", "--csv", "-")])
def test_a_dash_for_an_output_is_refused_before_the_run_and_no_file_called_dash_appears(
        tmp_path, args):
    done = exmor(*[str(ROOT / a) if a.startswith("examples/") else a for a in args],
                 cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    assert "'-' is not standard output here: give a file name" in done.stderr
    assert list(tmp_path.iterdir()) == []


def test_a_file_called_dash_is_written_when_given_by_its_full_path(tmp_path):
    # what the refusal of '-' advises (./- would not do: a path drops the ./)
    done = exmor("run", "--log", str(tmp_path / "-"), *QUICK, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "-").read_text().startswith("tick,")
