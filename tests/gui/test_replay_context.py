"""The replay window shows a run as the live window showed it: its arena wherever the log
is opened from, its goal, its named values and rule text, and only the controls a replay
has."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import QStyle

from exmor.behaviours.percept import Goal
from exmor.gui import map_paint
from exmor.session.experiment import Experiment, build_session
from exmor.session.options import parse_options
from exmor.session.replay import Recording
from tests.conftest import ROOT

pytestmark = pytest.mark.gui

RELATIVE_WORLD = Path("examples") / "worlds" / "one_obstacle.toml"
GOAL = Goal(300.0, -300.0, 0.0)


@pytest.fixture(scope="module")
def goal_log(tmp_path_factory):
    """`exmor run --world examples/worlds/one_obstacle.toml --goal 300,-300,0` from the
    repository's root, with named values of its own."""
    log = tmp_path_factory.mktemp("logs") / "run.csv"
    options = parse_options("[names.ir]\nfar = 40\nremote = 58\n[goal]\n"
                            "distance_tolerance = 25\n")
    with pytest.MonkeyPatch.context() as patch:
        patch.chdir(ROOT)
        session = build_session(Experiment(level="goal", world=RELATIVE_WORLD, goal=GOAL,
                                           options=options, log_path=log, max_time=40,
                                           seed=3))
        try:
            session.run()
        finally:
            session.close()
    return log


@pytest.fixture
def replay(qtbot, goal_log, tmp_path, monkeypatch):
    """The replay window on `goal_log`, opened from another folder."""
    from exmor.gui.replay_window import ReplayWindow

    monkeypatch.chdir(tmp_path)

    def open_window(log: Path = goal_log):
        window = ReplayWindow(Recording.load(log))
        qtbot.addWidget(window)
        window.show()
        qtbot.waitExposed(window)
        return window

    return open_window


def near(colour: QColor, want: QColor, tolerance: int = 40) -> bool:
    return all(abs(a - b) <= tolerance for a, b in zip(colour.getRgb()[:3], want.getRgb()[:3]))


def test_a_relative_world_opened_from_elsewhere_shows_its_arena(replay):
    window = replay()
    assert window.map_view.world is not None
    assert window.map_view.world.name == "one obstacle"
    status = window.status.currentMessage()
    assert "on the Khepera I twin in one obstacle" in status and "robot" not in status


def test_an_old_log_whose_world_is_gone_says_so_instead_of_a_robot(replay, goal_log,
                                                                   tmp_path):
    old = tmp_path / "old.csv"
    shutil.copy(goal_log, old)
    meta = json.loads(goal_log.with_suffix(".json").read_text())
    for key in ("world_toml", "cwd"):
        del meta["settings"][key]
    old.with_suffix(".json").write_text(json.dumps(meta))
    window = replay(old)
    status = window.status.currentMessage()
    assert window.map_view.world is None
    assert "robot" not in status
    assert f"the world file {RELATIVE_WORLD} is not found" in status
    assert window.status.toolTip() == status


def test_the_recorded_goal_is_drawn_with_its_heading_and_tolerance(replay):
    window = replay()
    view = window.map_view
    assert view.goal == GOAL and view.goal_active
    assert view.goal_tolerance == 25  # the run's options, not the defaults
    centre = view.widget_point(GOAL.x, GOAL.y).toPoint()
    ahead = view.widget_point(GOAL.x + 50, GOAL.y).toPoint()  # along the heading arrow
    drawn = view.grab().toImage()
    assert near(drawn.pixelColor(centre), map_paint.GOAL_COLOUR)
    along = [centre + (ahead - centre) * (k / 10) for k in range(3, 10)]  # the arrow's way
    assert all(near(drawn.pixelColor(point), map_paint.GOAL_COLOUR) for point in along)
    view.set_goal(None, active=False, tolerance=25)
    assert not near(view.grab().toImage().pixelColor(centre), map_paint.GOAL_COLOUR)


def test_the_hint_offers_only_what_a_replay_does_and_a_click_sets_no_goal(replay, qtbot):
    window = replay()
    view = window.map_view
    assert "goal" not in view.hint and "click" not in view.hint
    assert "pan" in view.hint and "play" in view.hint
    picked = []
    view.goal_picked.connect(picked.append)
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=QPoint(200, 200))
    assert picked == [] and view.goal == GOAL


def test_the_keys_the_hint_names_step_and_play(replay, qtbot):
    window = replay()
    window.slider.setValue(10)
    window.map_view.setFocus()
    qtbot.keyClick(window.map_view, Qt.Key.Key_Right)
    assert window.slider.value() == 11
    qtbot.keyClick(window.map_view, Qt.Key.Key_Left)
    qtbot.keyClick(window.map_view, Qt.Key.Key_Left)
    assert window.slider.value() == 9
    qtbot.keyClick(window.map_view, Qt.Key.Key_End)
    assert window.slider.value() == window.slider.maximum()
    qtbot.keyClick(window.map_view, Qt.Key.Key_Space)
    assert window.play_button.isChecked()
    qtbot.keyClick(window.map_view, Qt.Key.Key_Space)
    assert not window.play_button.isChecked()


def test_the_sensors_read_in_full_in_the_runs_named_values(replay):
    window = replay()
    recording = window.recording
    table = window.sensors.table
    metrics = table.fontMetrics()
    margin = 2 * (table.style().pixelMetric(QStyle.PixelMetric.PM_FocusFrameHMargin) + 1)
    seen_nothing = remote = False
    for index, record in enumerate(recording.records):
        window.show_index(index)
        for row in range(8):
            text = window.sensors.cell(row, 3)
            assert table.columnWidth(3) >= metrics.horizontalAdvance(text) + margin, text
            seen_nothing |= text == "nothing seen"
            remote |= text == "< remote"  # 40..58 mm: a name only this run's options have
        if seen_nothing and remote:
            break
    assert seen_nothing and remote


def test_the_fired_rules_line_of_the_file_is_shown(replay):
    window = replay()
    recording = window.recording
    index = next(i for i, r in enumerate(recording.records)
                 if r.level == "goal" and r.fired.isdigit())
    window.show_index(index)
    fired = recording.records[index].fired
    line = recording.rule_text("goal", fired)
    assert line.startswith(f"{fired}:")
    rule, _, comment = line.partition("//")
    shown = window.rule_line.text().splitlines()
    assert shown[:2] == [f"goal.rules, rule {fired}:", rule.rstrip()]
    assert shown[2:] == ([f"//{comment}"] if comment else [])  # the comment on its own line
    assert "visited" in window.sensors.fired_label.text()  # the rules walked on the way
    last = len(recording.records) - 1  # arrived: not a numbered rule
    window.show_index(last)
    assert window.rule_line.text() == ""


def test_a_stall_shows_in_the_banner_while_it_lasted(qtbot, tmp_path):
    from exmor.gui.replay_window import ReplayWindow

    # the vertex: goal_smooth.rules behind the triangle, with the escape off
    log = tmp_path / "vertex.csv"
    options = parse_options("[goal]\nescape = false\n")
    session = build_session(Experiment(level="goal", goal=Goal(330.0, -420.0), log_path=log,
                                       goal_file=ROOT / "examples" / "rules" /
                                       "goal_smooth.rules", options=options,
                                       world=ROOT / "examples" / "worlds" /
                                       "several_obstacles.toml", max_time=30))
    try:
        session.run()
    finally:
        session.close()
    recording = Recording.load(log)
    stuck = next(i for i, r in enumerate(recording.records) if r.stall)
    window = ReplayWindow(recording)
    qtbot.addWidget(window)
    window.show()
    window.show_index(stuck - 1)
    assert window.stall_banner.isHidden()
    window.show_index(stuck)
    assert window.stall_banner.isVisible()
    assert recording.records[stuck].stall[1:] in window.stall_banner.text.text()
