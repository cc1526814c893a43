"""Driving the window on the twin: start, pause, step, stop, reset, speed, closing."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt

from exmor.session.session import State
from tests.gui.conftest import WAIT_MS, run_until, ticks

pytestmark = pytest.mark.gui

STOP = b"D,0,0"


def last_command(host) -> bytes:
    return host.session.link.robot.port.device.transcript[-1].command


def frames(qtbot, window, n: int = 3) -> None:
    """Let the window draw `n` frames (its timer fires), instead of sleeping."""
    for _ in range(n):
        with qtbot.waitSignal(window.timer.timeout, timeout=WAIT_MS):
            pass


def test_start_moves_the_robot_and_the_status_bar_follows(qtbot, window, host):
    assert window.status.ticks.text() == "ticks 0"
    window.controls.start.trigger()
    qtbot.waitUntil(lambda: ticks(host) > 30, timeout=WAIT_MS)
    qtbot.waitUntil(lambda: window.status.ticks.text() not in ("ticks 0", ""),
                    timeout=WAIT_MS)
    qtbot.waitUntil(lambda: "pose x" in window.status.pose.text()
                    and window.status.pose.text() != "pose x 0 y 0 mm, 0°", timeout=WAIT_MS)
    record = host.session.last
    assert record.pose.x > 5  # it drove ahead
    assert "Hz run" in window.status.rate.text()
    assert window.status.link.text().startswith("Khepera I twin: empty box")
    assert not window.controls.start.isEnabled() and window.controls.pause.isEnabled()


def test_pause_stops_the_motors_and_holds(qtbot, window, host):
    run_until(qtbot, host, 20)
    window.controls.pause.trigger()
    assert host.state() is State.PAUSED
    assert host.session.link.twin.speeds() == (0, 0)
    assert last_command(host) == STOP
    held = ticks(host)
    frames(qtbot, window)
    assert ticks(host) == held
    assert window.status.state.text() == "paused"
    assert window.controls.start.text() == "Resume"


def test_step_advances_one_tick_then_stops_again(qtbot, window, host):
    run_until(qtbot, host, 10)
    window.controls.pause.trigger()
    before = ticks(host)
    window.controls.step.trigger()
    qtbot.waitUntil(lambda: ticks(host) == before + 1 and host.state() is State.PAUSED
                    and last_command(host) == STOP, timeout=WAIT_MS)
    frames(qtbot, window)
    assert ticks(host) == before + 1
    assert host.session.link.twin.speeds() == (0, 0)


def test_step_from_idle_starts_the_run_paused(qtbot, window, host):
    window.controls.step.trigger()
    qtbot.waitUntil(lambda: ticks(host) == 1 and host.state() is State.PAUSED,
                    timeout=WAIT_MS)


def test_stop_ends_the_run_with_the_motors_stopped(qtbot, window, host):
    run_until(qtbot, host, 30)
    assert host.runner.alive
    window.controls.stop.trigger()  # while the loop thread ticks
    qtbot.waitUntil(lambda: host.state() is State.FINISHED and not host.runner.alive,
                    timeout=WAIT_MS)
    assert last_command(host) == STOP
    assert host.session.result.message == "stopped by the user"
    qtbot.waitUntil(lambda: window.status.state.text() == "finished", timeout=WAIT_MS)


def test_start_after_the_end_begins_a_new_run_at_the_start(qtbot, window, host):
    run_until(qtbot, host, 30)
    host.stop()
    qtbot.waitUntil(lambda: host.state() is State.FINISHED, timeout=WAIT_MS)
    old = host.session
    qtbot.waitUntil(window.controls.start.isEnabled, timeout=WAIT_MS)  # as a user waits
    window.controls.start.trigger()
    assert host.session is not old and not old.link.robot.connected
    qtbot.waitUntil(lambda: ticks(host) > 3, timeout=WAIT_MS)
    assert host.session.start_world_pose == pytest.approx((60.0, 60.0, 1.5707963), abs=1e-6)
    assert old.link.twin.pose != pytest.approx(host.session.start_world_pose, abs=1.0)


def test_reset_puts_the_robot_back_at_the_start(qtbot, window, host):
    run_until(qtbot, host, 40)
    old = host.session
    window.controls.reset.trigger()
    assert host.session is not old
    assert old.state is State.FINISHED and not old.link.robot.connected
    assert host.state() is State.IDLE and ticks(host) == 0
    assert host.session.link.twin.pose == pytest.approx((60.0, 60.0, 1.5707963), abs=1e-6)


def test_the_speed_box_changes_the_twin_clock_while_it_runs(qtbot, window, host):
    run_until(qtbot, host, 5)
    clock = host.session.link.clock
    assert clock.rate is None
    window.controls.speed.setCurrentIndex(window.controls.speed.findData(10.0))
    assert clock.rate == 10.0
    window.controls.select_rate(None)
    assert clock.rate is None
    run_until(qtbot, host, 5)


def test_the_speed_box_shows_a_speed_set_without_it(qtbot, window, host):
    speed = window.controls.speed
    assert speed.currentData() is None  # the fixture runs as fast as possible
    host.set_rate(2.0)
    assert speed.currentData() == 2.0 and host.session.link.clock.rate == 2.0


def test_closing_the_window_stops_the_run_and_closes_the_link(qtbot, window, host):
    run_until(qtbot, host, 30)
    session, runner = host.session, host.runner
    window.close()
    assert not runner.alive
    assert session.state is State.FINISHED
    assert session.link.robot.port.device.transcript[-1].command == STOP
    assert not session.link.robot.connected
    assert host.session is None


def test_quit_stops_everything_too(qtbot, window, host):
    run_until(qtbot, host, 10)
    session, runner = host.session, host.runner
    window.quit_action.trigger()
    qtbot.waitUntil(lambda: not window.isVisible(), timeout=WAIT_MS)
    assert not runner.alive and not session.link.robot.connected
    assert session.link.robot.port.device.transcript[-1].command == STOP


def test_the_level_cannot_change_while_a_run_goes(qtbot, window, host):
    run_until(qtbot, host, 5)
    qtbot.waitUntil(lambda: not window.levels.level.isEnabled(), timeout=WAIT_MS)
    assert not host.set_level("avoid")
    host.stop()
    qtbot.waitUntil(lambda: window.levels.level.isEnabled(), timeout=WAIT_MS)
    assert host.set_level("avoid")
    assert [lv.name for lv in host.session.levels] == ["avoid"]


def test_every_level_can_be_chosen_and_explore_runs_with_all_below_it(qtbot, window, host):
    combo = window.levels.level
    assert [combo.itemData(i) for i in range(combo.count())] == [
        "avoid", "forward", "map", "goal", "explore"]
    assert all(combo.model().item(i).isEnabled() for i in range(combo.count()))
    assert host.set_level("explore")
    assert [lv.name for lv in host.session.levels] == ["avoid", "forward", "map", "goal",
                                                      "explore"]
    assert host.session.map_sink is not None  # exploring always maps
    run_until(qtbot, host, 20)
    host.stop()