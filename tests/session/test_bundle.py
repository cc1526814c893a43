"""Experiment bundles: one zip that reports a run and runs it again to the same result."""

from __future__ import annotations

import io
import json
import zipfile

import pytest

from exmor.cli import main as exmor_main
from exmor.session.bundle import read_bundle
from exmor.session.experiment import ExperimentError
from exmor.session.replay import Recording
from tests.conftest import ROOT, WORLDS

RULES = ROOT / "examples" / "rules"


def run(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    import contextlib

    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = exmor_main(["run", *args])
        except SystemExit as exc:  # argparse
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def test_a_bundle_holds_the_run_and_reruns_to_the_same_result(tmp_path):
    bundle = tmp_path / "student.zip"
    code, out, err = run("--world", str(WORLDS / "one_obstacle.toml"), "--goal", "260,-380",
                         "--seed", "4", "--map", "elfes",
                         "--goal-controller", str(RULES / "fig8a_move_while_turning.rules"),
                         "--bundle", str(bundle), "--json")
    assert code == 0, err
    first = json.loads(out)
    with zipfile.ZipFile(bundle) as archive:
        names = set(archive.namelist())
        assert names >= {"experiment.json", "summary.txt", "result.json", "options.toml",
                         "calibration.toml", "world.toml", "controllers/avoid.rules",
                         "controllers/goal.rules", "run.csv", "run.json", "map.png"}
        assert archive.read("controllers/goal.rules") == \
            (RULES / "fig8a_move_while_turning.rules").read_bytes()
        rows = archive.read("run.csv").decode().splitlines()
        assert len(rows) == 1 + first["ticks"]
        assert archive.read("map.png").startswith(b"\x89PNG")
        assert "exmor run --from student.zip" in archive.read("summary.txt").decode()
    code, out, err = run("--from", str(bundle), "--json")
    assert code == 0, err
    again = json.loads(out)
    for key in ("outcome", "ticks", "pose", "true_pose", "collisions", "goal_error"):
        assert again[key] == first[key], key
    assert again["map"]["scores"] == first["map"]["scores"]


def test_an_exploration_bundle_keeps_its_wall_follower(tmp_path):
    bundle = tmp_path / "explore.zip"
    code, out, err = run("--world", str(WORLDS / "l_room.toml"), "--level", "explore",
                         "--ideal", "--bundle", str(bundle), "--json")
    assert code == 0, err
    with zipfile.ZipFile(bundle) as archive:
        assert archive.read("controllers/forward.rules") == \
            (RULES / "wall_follow_left.rules").read_bytes()
        assert "run.sectors.jsonl" in archive.namelist()  # the log replays with its sectors
    experiment = read_bundle(bundle, tmp_path / "out")
    replayed = Recording.load(tmp_path / "out" / "run.csv")
    assert replayed.exploration_at(len(replayed.records) - 1).phase.value == "done"
    assert experiment.level == "explore" and experiment.ideal
    assert experiment.forward_file == tmp_path / "out" / "controllers" / "forward.rules"


@pytest.mark.parametrize(("content", "message"), [
    (b"not a zip at all", "cannot read the bundle"),
    (None, "not an ExmoR bundle"),
    ("traversal", "refusing the entry"),
])
def test_a_damaged_bundle_is_refused_naming_it(tmp_path, content, message):
    bundle = tmp_path / "bad.zip"
    if content is None:
        with zipfile.ZipFile(bundle, "w") as archive:
            archive.writestr("readme.txt", "hello")
    elif content == "traversal":
        with zipfile.ZipFile(bundle, "w") as archive:
            archive.writestr("experiment.json", "{}")
            archive.writestr("../evil.txt", "x")
    else:
        bundle.write_bytes(content)
    with pytest.raises(ExperimentError, match=message) as caught:
        read_bundle(bundle, tmp_path / "out")
    assert str(bundle) in str(caught.value)
    assert not (tmp_path / "evil.txt").exists()
    code, _, err = run("--from", str(bundle))
    assert code == 2 and str(bundle) in err


def test_a_bundle_keeps_the_calibration_of_its_worlds_light(tmp_path):
    # the default profile, auto, is the one of the twin's world's light: the bundle holds
    # that one, so that the run from the bundle reads its IR as the run did
    world = tmp_path / "daylight.toml"
    world.write_text((WORLDS / "one_obstacle.toml").read_text().replace(
        'light = "darkness"', 'light = "daylight"'))
    bundle = tmp_path / "daylight.zip"
    code, out, err = run("--world", str(world), "--goal", "260,-380", "--seed", "4",
                         "--bundle", str(bundle), "--json")
    assert code == 0, err
    with zipfile.ZipFile(bundle) as archive:
        assert 'light = "daylight"' in archive.read("calibration.toml").decode()
    code, again, err = run("--from", str(bundle), "--json")
    assert code == 0, err
    assert json.loads(again)["pose"] == json.loads(out)["pose"]


@pytest.fixture(scope="module")
def good_bundle(tmp_path_factory) -> bytes:
    bundle = tmp_path_factory.mktemp("good") / "good.zip"
    code, _, err = run("--max-time", "0.3", "--bundle", str(bundle))
    assert code == 0, err
    return bundle.read_bytes()


def _with_experiment(data: bytes, change) -> bytes:
    """The bundle `data` with its experiment.json changed by `change(dict)`: an object to
    write as JSON, or text to write as it is."""
    source, out = zipfile.ZipFile(io.BytesIO(data)), io.BytesIO()
    with zipfile.ZipFile(out, "w") as target:
        for name in source.namelist():
            content = source.read(name)
            if name == "experiment.json":
                changed = change(json.loads(content))
                content = (changed if isinstance(changed, str) else json.dumps(changed)).encode()
            target.writestr(name, content)
    return out.getvalue()


@pytest.mark.parametrize(("change", "message"), [
    (lambda e: [], "its experiment.json is no object"),  # AttributeError before
    (lambda e: {**e, "max_time": "x"}, "the time limit 'x' is no positive number"),  # ran on
    (lambda e: {**e, "max_time": -1}, "the time limit -1 is no positive number"),
    (lambda e: {**e, "seed": -1}, "the seed -1 is no whole number of at least 0"),
    (lambda e: {**e, "world": "../../../../etc/passwd"}, "a file outside it"),  # read it
    (lambda e: {**e, "controllers": {"avoid": "/etc/hostname"}}, "a file outside it"),
    (lambda e: {k: v for k, v in e.items() if k != "level"}, "lacks 'level'"),
    (lambda e: "[" * 100_000 + "]" * 100_000, "nested too deep"),  # RecursionError
])
def test_an_experiment_json_that_is_wrong_is_refused_before_the_run(
        good_bundle, tmp_path, change, message):
    bundle = tmp_path / "bad.zip"
    bundle.write_bytes(_with_experiment(good_bundle, change))
    code, out, err = run("--from", str(bundle))
    assert code == 2 and out == "", err
    assert err.startswith(f"exmor run: {bundle}: a damaged bundle: ") and message in err, err


def test_a_device_is_no_bundle():
    code, _, err = run("--from", "/dev/zero")  # read without end before
    assert code == 2 and err == "exmor run: /dev/zero: not a bundle file\n"
