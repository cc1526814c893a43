"""How the last run ended stays on screen, whole, until the next run starts."""

from __future__ import annotations

import pytest

from exmor.behaviours.percept import Goal
from exmor.geometry import Pose
from exmor.gui.outcome_banner import outcome_kind, outcome_text
from exmor.session.records import Outcome, RunResult
from exmor.session.session import State
from tests.gui.conftest import WAIT_MS, run_until

pytestmark = pytest.mark.gui


def result(outcome: Outcome, message: str, **more) -> RunResult:
    return RunResult(outcome=outcome, sim_time=12.34, wall_time=0.1, ticks=205,
                     pose=Pose(), message=message, **more)


def test_each_way_a_run_ends_gets_its_own_colour():
    truly_there = {"distance": 12.0, "heading": None}
    off = {"distance": 193.0, "heading": None}
    assert outcome_kind(result(Outcome.GOAL_REACHED, "the goal was reached",
                               goal_error=truly_there)) == "good"
    assert outcome_kind(result(Outcome.GOAL_REACHED, "the goal was reached",
                               goal_error=None)) == "good"  # a real robot: no truth
    assert outcome_kind(result(
        Outcome.GOAL_REACHED, "the goal was reached by the odometry; truly 193 mm off",
        goal_error=off)) == "warn"
    assert outcome_kind(result(Outcome.EXPLORED, "explored")) == "good"
    assert outcome_kind(result(Outcome.TIME_LIMIT, "the time limit of 60 s was reached")) \
        == "warn"
    assert outcome_kind(result(Outcome.ERROR, "link failure: gone")) == "bad"
    assert outcome_kind(result(Outcome.STOPPED, "stopped by the user")) == "info"
    gave_up = result(Outcome.STOPPED, "the exploration gave up")
    gave_up.extra["exploration"] = {"complete": False}
    assert outcome_kind(gave_up) == "warn"


def test_the_words_are_the_cores_whole_sentence_with_time_and_ticks():
    text = outcome_text(result(
        Outcome.GOAL_REACHED, "the goal was reached by the odometry; truly 193 mm off, "
        "after pushing 3.5 s <&>", goal_error={"distance": 193.0, "heading": None}))
    assert text.startswith("<b>⚠ Run ended: The goal was reached by the odometry; truly "
                           "193 mm off, after pushing 3.5 s &lt;&amp;&gt;</b>")
    assert text.endswith("(12.3 s, 205 ticks)")


def test_the_banner_stays_after_the_run_and_goes_when_the_next_starts(qtbot, window, host):
    banner = window.outcome_banner
    assert host.set_level("goal")
    host.set_goal(Goal(150.0, 0.0))
    window.frame()
    assert not banner.isVisible()
    host.start()
    qtbot.waitUntil(lambda: host.state() is State.FINISHED, timeout=WAIT_MS)
    window.frame()
    assert banner.isVisible() and banner.kind == "good"
    assert "✓ Run ended: The goal was reached" in banner.text.text()
    for _ in range(5):  # frames go on; the words stay (the status bar's did not, 15 s)
        window.frame()
    assert banner.isVisible()
    label = banner.text
    assert label.height() >= label.heightForWidth(label.width())  # no line cut off
    banner.dismiss.click()
    window.frame()
    assert not banner.isVisible()  # dismissed: hidden for this run's result
    window.controls.reset.trigger()
    assert host.set_level("avoid")
    host.set_max_time(None)  # a run that goes on until stopped
    run_until(qtbot, host, 5)
    window.frame()
    assert host.state() is State.RUNNING
    assert not banner.isVisible()  # a run under way has no ending yet
    host.stop()
    qtbot.waitUntil(lambda: host.state() is State.FINISHED, timeout=WAIT_MS)
    window.frame()
    assert banner.isVisible() and banner.kind == "info"
    assert "■ Run ended: Stopped by the user" in banner.text.text()
