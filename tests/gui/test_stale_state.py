"""What an earlier run, session or choice leaves behind in the window must not stay there.

After Reset, Stop, a failed connect, a finished exploration or a cancelled file dialog the
window shows what is true now: no old pose or time, no robot without a session, no
"next" sector once nothing is headed for, no kind of controller that does not run. And a
time limit typed while the robot runs ends that run.
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QFileDialog

from exmor.behaviours.percept import Goal
from exmor.gui import map_paint as paint
from exmor.gui.connect_dialog import LinkChoice
from exmor.session.records import Outcome
from exmor.session.session import State
from tests.gui.conftest import RULES, WAIT_MS, WORLDS, run_until, ticks

pytestmark = pytest.mark.gui


def near(colour, target, tolerance: int = 40) -> bool:
    return all(abs(a - b) <= tolerance for a, b in
               zip((colour.red(), colour.green(), colour.blue()),
                   (target.red(), target.green(), target.blue())))


def count_pixels(widget, target, tolerance: int = 40) -> int:
    """How many pixels of the widget have about the colour `target`."""
    image = widget.grab().toImage().convertToFormat(QImage.Format.Format_RGB888)
    rows = np.frombuffer(image.constBits(), np.uint8).reshape(
        image.height(), image.bytesPerLine())[:, :image.width() * 3]
    pixels = rows.reshape(image.height(), image.width(), 3).astype(int)
    wanted = np.array([target.red(), target.green(), target.blue()])
    return int((np.abs(pixels - wanted) <= tolerance).all(axis=2).sum())


def type_time_limit(qtbot, window, seconds: int, *, enter: bool = True) -> None:
    spin = window.levels.time_limit
    spin.setFocus()
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin, str(seconds))
    if enter:
        qtbot.keyClick(spin, Qt.Key.Key_Return)


# -- the time limit ----------------------------------------------------------------------


def test_a_time_limit_typed_during_a_run_ends_that_run(qtbot, window, host, runs_dir):
    run_until(qtbot, host, 30)
    limit = math.ceil(host.session.last.time) + 3
    type_time_limit(qtbot, window, limit)
    assert "this run ends at" in window.status.currentMessage()
    qtbot.waitUntil(lambda: not host.runner.alive, timeout=WAIT_MS)  # its log written
    result = host.session.result
    assert result.outcome is Outcome.TIME_LIMIT
    assert limit <= result.sim_time < limit + 0.5
    meta = json.loads(next(runs_dir.glob("*.json")).read_text())
    assert meta["result"]["outcome"] == "time_limit"
    assert meta["settings"]["max_time"] == limit  # the log says the limit that applied
    assert host.built.max_time == limit  # and so does the exported experiment


def test_typing_a_limit_takes_it_only_on_enter(qtbot, window, host):
    """Typing 120 passes through 1 and 12: a run past 12 s must not end on the way."""
    run_until(qtbot, host, 30)
    type_time_limit(qtbot, window, 120, enter=False)
    assert host.session.max_time is None
    qtbot.keyClick(window.levels.time_limit, Qt.Key.Key_Return)
    assert host.session.max_time == 120
    assert host.state() is State.RUNNING


def test_a_limit_already_passed_ends_the_run_and_says_so(qtbot, window, host):
    run_until(qtbot, host, 30)
    qtbot.waitUntil(lambda: host.session.last.time > 2, timeout=WAIT_MS)
    type_time_limit(qtbot, window, 1)
    assert "already run" in window.status.currentMessage()
    qtbot.waitUntil(lambda: host.state() is State.FINISHED, timeout=WAIT_MS)
    assert host.session.result.outcome is Outcome.TIME_LIMIT


# -- the status bar ----------------------------------------------------------------------


def test_reset_clears_the_pose_and_the_time_of_the_last_run(qtbot, window, host):
    run_until(qtbot, host, 40)
    host.stop()
    qtbot.waitUntil(lambda: not host.runner.alive, timeout=WAIT_MS)
    window.frame()
    assert window.status.pose.text() != "pose –" and "sim" in window.status.time.text()
    window.controls.reset.trigger()
    window.frame()
    assert window.status.ticks.text() == "ticks 0"
    assert window.status.pose.text() == "pose –"
    assert window.status.time.text() == "–"
    assert window.status.state.text() == "idle"


def test_a_run_that_does_not_tick_has_no_loop_rate(qtbot, window, host):
    run_until(qtbot, host, 40)
    qtbot.waitUntil(lambda: "– Hz run" not in window.status.rate.text(), timeout=WAIT_MS)
    host.stop()
    qtbot.waitUntil(lambda: not host.runner.alive, timeout=WAIT_MS)
    window.frame()
    assert window.status.rate.text() == "– Hz run · – Hz wall"


def test_a_failed_connect_leaves_no_old_state_on_the_map_or_the_status_bar(qtbot, window,
                                                                           host):
    assert host.set_level("goal")
    host.set_goal(Goal(200.0, 0.0))
    run_until(qtbot, host, 20)
    host.stop()
    qtbot.waitUntil(lambda: not host.runner.alive, timeout=WAIT_MS)
    window.frame()
    assert window.outcome_banner.isVisible()
    assert "Run ended: " in window.outcome_banner.text.text()
    assert count_pixels(window.map_view, paint.TRUE_COLOUR) > 0  # the robot, its path
    assert count_pixels(window.map_view, paint.GOAL_COLOUR) > 0
    assert not window.connect_to(LinkChoice(False, port="/dev/no-such-port", baud=9600))
    window.frame()
    assert count_pixels(window.map_view, paint.TRUE_COLOUR) == 0
    assert count_pixels(window.map_view, paint.GOAL_COLOUR) == 0
    assert count_pixels(window.map_view, paint.ODOMETRY_COLOUR) == 0
    status = window.status
    assert (status.ticks.text(), status.pose.text(), status.time.text()) == (
        "ticks 0", "pose –", "–")
    assert status.currentMessage() == ""
    assert not window.outcome_banner.isVisible()  # not how a session that is gone ended
    assert "no-such-port" in status.error.text()
    before = host.goal
    qtbot.mouseClick(window.map_view, Qt.MouseButton.LeftButton)  # nothing to aim at
    assert host.goal == before


# -- the exploration -----------------------------------------------------------------------


def test_a_finished_exploration_outlines_no_next_sector(qtbot, window, host):
    assert host.connect_twin(WORLDS / "empty.toml", ideal=True)
    assert host.set_level("explore")
    host.start()
    qtbot.waitUntil(lambda: not host.runner.alive, timeout=30_000)
    assert host.session.result.outcome is Outcome.EXPLORED
    window.frame()
    view = window.map_view
    snap = view.snapshot
    picture = snap.exploration
    assert picture.target is not None  # the core still names the last target ...
    # ... but the map draws only the sectors (no robot or path over the outline)
    view.set_snapshot(dataclasses.replace(snap, record=None, true_path=[],
                                          odometry_path=[]))
    image = view.grab().toImage()
    i, j = picture.target
    size = picture.sectors.size
    x0, y0 = picture.sectors.x0 + i * size, picture.sectors.y0 + j * size
    edge = [view.widget_point(x0 + size * k / 8, y0).toPoint() for k in range(1, 8)]
    edge += [view.widget_point(x0, y0 + size * k / 8).toPoint() for k in range(1, 8)]
    blue = [p for p in edge if near(image.pixelColor(p), paint.SECTOR_TARGET, 50)]
    assert blue == []


# -- the levels panel --------------------------------------------------------------------


def cancel_dialogs(monkeypatch) -> list[str]:
    asked = []

    def cancelled(parent, title, folder, pattern):
        asked.append(pattern)
        return "", ""
    monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(cancelled))
    return asked


def test_a_cancelled_fuzzy_choice_shows_the_rules_that_still_run(qtbot, window, host,
                                                                  monkeypatch):
    asked = cancel_dialogs(monkeypatch)
    row = window.levels.rows["avoid"]
    row.kind.setCurrentIndex(1)
    row.kind.activated.emit(1)  # the user picks "fuzzy": the file dialog opens at once
    assert asked and "*.fcl" in asked[0]
    assert row.kind.currentText() == "rules"
    assert host.rules_path("avoid").suffix == ".rules"
    row.kind.setCurrentIndex(1)  # the same through the file button
    row.file.click()
    assert row.kind.currentText() == "rules"


def test_every_error_of_a_refused_file_can_be_read(qtbot, window, host, tmp_path):
    broken = tmp_path / "broken.rules"
    broken.write_text("// " + "a long comment that says what these rules do " * 4 + "\n"
                      "0: ir2<farr; #10; #1\n"
                      "1: ir3<fra; v=slow; #2\n")
    row = window.levels.rows["avoid"]
    assert not row._use(broken)
    text = row.problem.text()
    assert text.startswith("broken.rules not used: line 2, column 8: unknown named value "
                           "`farr` (did you mean `far`?)")
    assert "and 3 more errors" in text
    tip = row.problem.toolTip()
    assert tip.count("error:") == 4 and str(broken) in tip
    window.frame()
    qtbot.waitUntil(lambda: row.problem.isVisible(), timeout=WAIT_MS)
    qtbot.wait(50)
    label = row.problem
    assert label.height() >= label.heightForWidth(label.width())  # no line cut off
    assert row._use(RULES / "avoid.rules")
    assert not row.problem.isVisible()


# -- why a run ended -----------------------------------------------------------------------


def logged_results(runs_dir) -> list[str]:
    results = [json.loads(p.read_text())["result"] for p in sorted(runs_dir.glob("*.json"))]
    return [r["message"] for r in results if r is not None]


def test_a_run_ended_by_reset_or_connect_says_so_in_its_log(qtbot, window, host, runs_dir):
    run_until(qtbot, host, 20)
    window.controls.reset.trigger()  # while the robot runs
    run_until(qtbot, host, 20)
    assert host.connect_twin(WORLDS / "several_obstacles.toml")
    assert sorted(logged_results(runs_dir)) == sorted([
        "reset by the user", "ended by connecting to another world or robot"])
