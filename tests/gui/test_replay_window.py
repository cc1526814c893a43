"""`exmor replay`: a recorded run in a window, with a time slider and Play."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace

import pytest

from exmor.file_kinds import PICTURES
from exmor.session.experiment import Experiment, build_session
from exmor.session.mapping import MapSettings
from tests.gui.conftest import WORLDS

pytestmark = pytest.mark.gui


@pytest.fixture
def recorded(tmp_path):
    log = tmp_path / "run.csv"
    session = build_session(Experiment(level="forward", world=WORLDS / "one_obstacle.toml",
                                       map=MapSettings(method="elfes"), log_path=log,
                                       max_time=15, seed=3))
    try:
        session.run()
    finally:
        session.close()
    return log


def test_the_slider_shows_each_recorded_tick_with_its_map(qtbot, recorded):
    from exmor.gui.replay_window import ReplayWindow
    from exmor.session.replay import Recording

    recording = Recording.load(recorded)
    window = ReplayWindow(recording)
    qtbot.addWidget(window)
    window.show()
    ticks = len(recording.records)
    assert window.slider.maximum() == ticks - 1
    middle = ticks // 2
    window.slider.setValue(middle)
    snap = window.map_view.snapshot
    assert snap.record == recording.records[middle]
    assert len(snap.odometry_path) == len(recording.path_until(middle))
    assert snap.map_image is not None
    early = window.maps.image_at(5).prob
    assert (snap.map_image.prob != 0.5).sum() > (early != 0.5).sum()  # the map grew since
    assert window.sensors.cell(0, 1) == str(recording.records[middle].raw[0])
    assert f"t = {recording.records[middle].time:.1f} s" in window.time_label.text()
    assert window.map_view.world is not None and window.map_view.world.name == "one obstacle"


def test_play_moves_through_the_run_and_stops_at_its_end(qtbot, recorded):
    from exmor.gui.replay_window import ReplayWindow
    from exmor.session.replay import Recording

    window = ReplayWindow(Recording.load(recorded))
    qtbot.addWidget(window)
    window.speed = 40.0
    window.play_button.setChecked(True)
    qtbot.waitUntil(lambda: window.slider.value() > 20, timeout=5000)
    qtbot.waitUntil(lambda: not window.play_button.isChecked(), timeout=10_000)
    assert window.slider.value() == window.slider.maximum()
    assert window.play_button.text() == "Play"


def test_exmor_replay_saves_a_picture_and_refuses_a_damaged_log(recorded, tmp_path):
    for picture in (tmp_path / "replay.png", tmp_path / "replay.jpg"):
        for _ in range(2):  # the second replaces the first: it carries ExmoR's mark
            out = subprocess.run([sys.executable, "-m", "exmor", "replay", str(recorded),
                                  "--at", "7", "--screenshot", str(picture)],
                                 capture_output=True, text=True, timeout=120)
            assert out.returncode == 0, out.stderr
        data = picture.read_bytes()
        assert PICTURES[picture.suffix].recognises(data[:65536], data[-65536:])
    lines = recorded.read_text().splitlines()
    fields = lines[4].split(",")
    fields[3] = "lots"  # raw1 of the fourth tick
    lines[4] = ",".join(fields)
    broken = tmp_path / "broken.csv"
    broken.write_text("\n".join(lines) + "\n")
    out = subprocess.run([sys.executable, "-m", "exmor", "replay", str(broken)],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 2
    assert f"{broken}:5:4" in out.stderr


def test_an_exploration_replays_with_its_sectors(qtbot, tmp_path):
    from exmor.gui.replay_window import ReplayWindow
    from exmor.session.replay import Recording

    log = tmp_path / "explore.csv"
    session = build_session(Experiment(level="explore", world=WORLDS / "one_obstacle.toml",
                                       ideal=True, log_path=log, max_time=150))
    try:
        session.run()
    finally:
        session.close()
    recording = Recording.load(log)
    window = ReplayWindow(recording)
    qtbot.addWidget(window)
    window.show()
    window.slider.setValue(0)
    assert window.map_view.snapshot.exploration.sectors is None  # the outer wall not yet done
    window.slider.setValue(window.slider.maximum())
    picture = window.map_view.snapshot.exploration
    assert picture is not None and picture == recording.exploration_at(window.slider.maximum())
    assert picture.sectors is not None
    with_sectors = window.map_view.grab().toImage()
    view = window.map_view
    view.set_snapshot(replace(view.snapshot, exploration=None, version=-1))
    without = view.grab().toImage()
    assert with_sectors != without  # the sectors are drawn over the map
