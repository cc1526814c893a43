"""Mapping in whole runs on the twin: maps of the walls, scores in the result, files."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from exmor.session.experiment import Experiment, ExperimentError, build_session
from exmor.session.mapping import MapSettings
from exmor.session.options import Options
from tests.conftest import ROOT, WORLDS

ONE_OBSTACLE = WORLDS / "one_obstacle.toml"


def mapped(method: str, *, ideal: bool = True, world=ONE_OBSTACLE, options=None, **kw):
    exp = Experiment(level="forward", world=world, ideal=ideal, max_time=90,
                     map=MapSettings(method=method, **kw), options=options or Options())
    session = build_session(exp)
    try:
        return session.run(), session
    finally:
        session.close()


@pytest.mark.parametrize("method", ["elfes", "beckerman-oblow", "borenstein-koren", "log-odds"])
def test_a_run_along_the_walls_maps_them_for_every_method(method):
    # In this world the default avoid rules take the robot round the arena along the
    # walls and the obstacle, so this is the wall-following run.
    result, session = mapped(method)
    scores = result.extra["map"]["scores"]
    assert result.extra["map"]["method"] == method
    assert scores["f1_tol"] >= 0.8, scores
    assert scores["coverage"] >= 0.8
    assert session.map_sink.grid_map.updates == result.ticks


def test_static_storage_drops_what_lies_outside_and_counts_it():
    result, _ = mapped("elfes", storage="static", extent=(-50.0, -200.0, 200.0, 100.0))
    assert result.extra["map"]["storage"] == "static"
    assert result.extra["map"]["dropped"] > 0


def test_the_wrong_light_profile_makes_a_worse_map(tmp_path):
    # The paper's lesson: keep the light as it was when the sensors were measured. In a
    # bright world the darkness profile reads every reflection as nearer than it is.
    bright = tmp_path / "bright.toml"
    bright.write_text(ONE_OBSTACLE.read_text().replace('light = "darkness"', 'light = "daylight"'))
    base = Options()
    right = base.replace(sensors=base.sensors.replace(profile="daylight"))
    wrong = base.replace(sensors=base.sensors.replace(profile="darkness"))
    for method in ("elfes", "borenstein-koren"):
        good = mapped(method, world=bright, options=right)[0].extra["map"]["scores"]
        bad = mapped(method, world=bright, options=wrong)[0].extra["map"]["scores"]
        assert bad["f1_tol"] < good["f1_tol"] - 0.05, (method, good, bad)
        assert bad["map_score"] > good["map_score"]


def test_mapping_needs_a_moving_level():
    with pytest.raises(ExperimentError, match="forward and above"):
        build_session(Experiment(level="avoid", map=MapSettings()))


def test_bad_map_settings_are_refused():
    for bad in ({"method": "sonar"}, {"cell": 0}, {"sensors": (9,)}):
        with pytest.raises(ValueError):
            MapSettings(**bad)


@pytest.mark.parametrize("suffix", [".png", ".pgm", ".npz"])
def test_exmor_run_saves_the_map_and_reports_it(tmp_path, suffix):
    out = tmp_path / f"map{suffix}"
    proc = subprocess.run(
        [sys.executable, "-m", "exmor", "run", "--world", str(ONE_OBSTACLE), "--ideal",
         "--map", "borenstein-koren", "--cell", "10", "--map-sensors", "0,1,2,3,4,5",
         "--max-time", "30", "--map-out", str(out), "--json"],
        capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)["map"]
    assert report["method"] == "borenstein-koren" and report["cell"] == 10.0
    assert report["sensors"] == [0, 1, 2, 3, 4, 5]
    assert report["file"] == str(out)
    data = out.read_bytes()
    if suffix == ".png":
        assert data.startswith(b"\x89PNG\r\n\x1a\n")
    elif suffix == ".pgm":
        assert data.startswith(b"P5")
        assert "resolution: 0.01" in out.with_suffix(".yaml").read_text()
    else:
        with np.load(out) as arrays:
            assert "prob" in arrays.files or any("prob" in f for f in arrays.files)


def test_a_bad_map_file_name_is_a_clear_error():
    proc = subprocess.run([sys.executable, "-m", "exmor", "run", "--map", "elfes",
                           "--map-out", "map.jpg"], capture_output=True, text=True, cwd=ROOT,
                          timeout=60)
    assert proc.returncode == 2
    assert "map.jpg" in proc.stderr and ".png" in proc.stderr
