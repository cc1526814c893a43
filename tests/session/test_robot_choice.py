"""Picking a robot on the command line (`--robot` on run, compare, calibrate), a ksim://
URL that names another robot, and what a run's records say of the robot it drove."""

from __future__ import annotations

import csv
import json
import math
import zipfile

import pytest

from exmor.calibration import load_profile
from exmor.cli import main
from exmor.khepera.ports import CannotOpen
from exmor.khepera.profiles import KHEPERA_1, KHEPERA_2
from exmor.session.options import parse_options
from exmor.session.replay import Recording
from exmor.session.robot_choice import choose_robot, twin_url
from tests.conftest import ROOT

EMPTY = str(ROOT / "examples" / "worlds" / "empty.toml")
K2 = {"model": "khepera2", "title": "Khepera II"}


def run_json(capsys, *argv: str) -> tuple[int, dict | None, str]:
    """`exmor run ARGV --json`: exit status, the printed result, stderr."""
    code = main(["run", *argv, "--json"])
    captured = capsys.readouterr()
    return code, (json.loads(captured.out) if captured.out.strip() else None), captured.err


def odometry_error(result: dict) -> float:
    """mm between where the odometry and the twin put the robot at the end."""
    pose, true = result["pose"], result["true_pose"]
    return math.hypot(pose["x"] - true["x"], pose["y"] - true["y"])


def test_a_khepera_ii_run_records_its_robot_and_its_odometry_follows_its_path(capsys,
                                                                             tmp_path):
    log = tmp_path / "k2.csv"
    code, result, err = run_json(capsys, "--robot", "khepera2", "--world", EMPTY, "--ideal",
                                 "--max-time", "10", "--log", str(log))
    assert code == 0, err
    assert result["robot"] == K2
    # The Khepera II counts 0.08 mm per step, the Khepera I 1/12 mm: a Khepera I's units
    # on it put the robot about 4 % of its path too far (16 mm here).
    assert result["path_length"] > 300
    assert odometry_error(result) < 0.005 * result["path_length"]
    settings = json.loads(log.with_suffix(".json").read_text())["settings"]
    assert settings["robot"] == K2
    assert parse_options(settings["options_toml"]).robot.model == "khepera2"
    assert Recording.load(log).options.robot.profile is KHEPERA_2


def test_a_khepera_i_run_keeps_its_result_as_it_was_and_its_log_names_the_robot(capsys,
                                                                               tmp_path):
    log = tmp_path / "k1.csv"
    code, result, err = run_json(capsys, "--world", EMPTY, "--max-time", "3",
                                 "--log", str(log))
    assert code == 0, err
    assert "robot" not in result  # no robot in a result means the Khepera I, as before
    settings = json.loads(log.with_suffix(".json").read_text())["settings"]
    assert settings["robot"] == {"model": "khepera1", "title": "Khepera I"}


def test_robot_overrides_the_options_files_model_and_drops_its_measured_body(capsys,
                                                                            tmp_path):
    options = tmp_path / "class.toml"
    options.write_text('[robot]\nmodel = "khepera2"\nwheel_base = 56\n', encoding="utf-8")
    logs = {}
    for name, extra in (("file", []), ("k1", ["--robot", "khepera1"]),
                        ("same", ["--robot", "khepera2"])):
        logs[name] = tmp_path / f"{name}.csv"
        code, _, err = run_json(capsys, "--options", str(options), "--max-time", "1",
                                "--log", str(logs[name]), *extra)
        assert code == 0, err
    robot = {name: parse_options(json.loads(log.with_suffix(".json").read_text())
                                 ["settings"]["options_toml"]).robot
             for name, log in logs.items()}
    assert (robot["file"].model, robot["file"].wheel_base) == ("khepera2", 56)
    # the 56 mm were measured on the file's Khepera II: a Khepera I gets its own 53
    assert (robot["k1"].model, robot["k1"].body().wheel_base) == ("khepera1", 53)
    assert (robot["same"].model, robot["same"].wheel_base) == ("khepera2", 56)


def test_an_unknown_robot_is_refused_naming_the_known_ones(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["run", "--robot", "khepera3"])
    assert stop.value.code == 2
    assert "invalid choice: 'khepera3' (choose from 'khepera1', 'khepera2', 'epuck')" in \
        capsys.readouterr().err
    with pytest.raises(ValueError, match="unknown robot 'khepera3'; known: khepera1, "
                                         "khepera2, epuck"):
        choose_robot(parse_options(""), "khepera3")


def test_a_ksim_url_naming_another_robot_is_refused(capsys):
    code, result, err = run_json(capsys, "--port", "ksim://?robot=khepera2", "--max-time", "1")
    assert code == 2 and result is None
    assert ("ksim://?robot=khepera2 is a Khepera II twin, but the robot chosen is the Khepera "
            "I (khepera1)") in err
    assert "--robot khepera2" in err and "leave robot= out of the URL" in err


def test_a_ksim_url_naming_no_robot_is_the_twin_of_the_robot_chosen(capsys):
    code, result, err = run_json(capsys, "--port", "ksim://?seed=1&noise=0", "--robot",
                                 "khepera2", "--max-time", "10")
    assert code == 0, err
    assert result["robot"] == K2
    assert odometry_error(result) < 0.005 * result["path_length"]  # the twin is a Khepera II


def test_twin_url_adds_the_robot_keeps_the_rest_and_leaves_devices_alone():
    assert twin_url("ksim://", KHEPERA_2) == "ksim://?robot=khepera2"
    assert twin_url("ksim://?world=a b.toml&seed=2", KHEPERA_2) == \
        "ksim://?world=a b.toml&seed=2&robot=khepera2"
    assert twin_url("ksim://?robot=Khepera2", KHEPERA_2) == "ksim://?robot=Khepera2"
    assert twin_url("/dev/ttyUSB0", KHEPERA_2) == "/dev/ttyUSB0"
    with pytest.raises(CannotOpen, match="unknown robot 'k9'; known: khepera1"):
        twin_url("ksim://?robot=k9", KHEPERA_1)


def test_a_bundle_names_its_robot_and_runs_again_on_it(capsys, tmp_path):
    bundle = tmp_path / "k2.zip"
    code, first, err = run_json(capsys, "--robot", "khepera2", "--goal", "200,-100",
                                "--seed", "2", "--bundle", str(bundle))
    assert code == 0, err
    with zipfile.ZipFile(bundle) as archive:
        described = json.loads(archive.read("experiment.json"))
        summary = archive.read("summary.txt").decode()
        result = json.loads(archive.read("result.json"))
    assert described["robot"] == K2 and result["robot"] == K2
    assert summary.startswith("ExmoR experiment: level goal on the Khepera II twin")
    code, again, err = run_json(capsys, "--from", str(bundle))
    assert code == 0, err
    assert again["robot"] == K2 and again["pose"] == first["pose"]


def _csv_rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def test_compare_on_the_khepera_ii_says_so_in_its_table_csv_and_report(capsys, tmp_path):
    files = [str(ROOT / "examples" / "rules" / name)
             for name in ("fig7a_turn_then_go.rules", "fig8a_move_while_turning.rules")]
    runs = {}
    for robot in ("khepera1", "khepera2"):
        out = tmp_path / robot
        code = main(["compare", *files, "--robot", robot, "--goals", "0,-450", "350,350",
                     "--seeds", "1", "--jobs", "2", "--csv", str(out / "trials.csv"),
                     "--report", str(out / "report.html")])
        runs[robot] = (code, capsys.readouterr().out, out)
    code, table, out = runs["khepera2"]
    assert code == 0
    assert "on the Khepera II twin (khepera2)" in table
    trials, summary = _csv_rows(out / "trials.csv"), _csv_rows(out / "trials.summary.csv")
    assert len(trials) == 4 and len(summary) == 2
    assert {(r["robot"], r["robot_title"]) for r in trials + summary} == \
        {("khepera2", "Khepera II")}
    report = (out / "report.html").read_text()
    assert "<h1>exmor compare: the goal exercise on the Khepera II</h1>" in report
    assert "robot: Khepera II (khepera2)" in report
    code, table, out = runs["khepera1"]
    assert code == 0 and table.splitlines()[-1].startswith(" 2  ")  # as it always was
    k1_trials = _csv_rows(out / "trials.csv")
    assert "robot" not in k1_trials[0]  # the Khepera I's CSV keeps its columns
    # the trials (run in other processes) drove the robot asked for: other times
    assert [r["time"] for r in k1_trials] != [r["time"] for r in trials]


def test_calibrate_measures_the_robot_asked_for(capsys, tmp_path):
    out = {}
    for robot in ("khepera1", "khepera2"):
        out[robot] = tmp_path / f"{robot}.toml"
        assert main(["calibrate", "--robot", robot, "--ideal", "--out",
                     str(out[robot])]) == 0
        assert f"wrote {out[robot]}" in capsys.readouterr().out
    k1, k2 = load_profile(out["khepera1"]), load_profile(out["khepera2"])
    assert k1.name == "on the Khepera I twin, darkness"
    assert k2.name == "on the Khepera II twin, darkness"
    # a Khepera II's sensors sit 8.5 mm inside its body's edge: 5 mm cannot be measured
    assert k1.sensors[0].distances[0] == 5 and k2.sensors[0].distances[0] == 10
    assert k1.sensors[0].distances[-1] == k2.sensors[0].distances[-1] == 70


def test_calibrate_refuses_a_url_of_another_robot(capsys, tmp_path):
    code = main(["calibrate", "--robot", "khepera2", "--port", "ksim://?robot=khepera1",
                 "--out", str(tmp_path / "x.toml")])
    assert code == 2
    assert "is a Khepera I twin, but the robot chosen is the Khepera II" in \
        capsys.readouterr().err
    assert not (tmp_path / "x.toml").exists()


def test_a_log_older_than_robot_models_replays_as_a_khepera_i(capsys, tmp_path):
    log = tmp_path / "run.csv"
    code, _, err = run_json(capsys, "--robot", "khepera2", "--max-time", "2", "--log",
                            str(log))
    assert code == 0, err
    meta = json.loads(log.with_suffix(".json").read_text())
    del meta["settings"]["robot"]
    toml = meta["settings"]["options_toml"]
    meta["settings"]["options_toml"] = toml[:toml.index("[robot]")] + toml[toml.index("[link]"):]
    log.with_suffix(".json").write_text(json.dumps(meta))
    recording = Recording.load(log)
    assert recording.options.robot.profile is KHEPERA_1
    assert len(recording.records) == meta["result"]["ticks"]
