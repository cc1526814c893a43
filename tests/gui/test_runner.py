"""The worker-thread runner on its own (no Qt): pause, step and stop against a loop that
runs as fast as the CPU allows, many times over, so a race would show."""

from __future__ import annotations

import threading

import pytest

from exmor.clock import PacedClock
from exmor.gui.runner import SessionRunner
from exmor.session.experiment import Experiment, build_session
from exmor.session.session import State

pytestmark = pytest.mark.gui

STOP = b"D,0,0"


@pytest.fixture
def runner():
    session = build_session(Experiment(level="forward", max_time=None),
                            clock=PacedClock(None))
    runner = SessionRunner(session)
    yield runner
    runner.close()


def wait_for_ticks(runner, n: int) -> None:
    """Block until the loop has made n more ticks (a listener event, not a sleep)."""
    done = threading.Event()
    target = runner.session.ticks + n

    def listener(record):
        if record.tick + 1 >= target:
            done.set()

    runner.session.listeners.append(listener)
    try:
        assert done.wait(10), "the loop did not tick"
    finally:
        runner.session.listeners.remove(listener)


def last_command(runner) -> bytes:
    return runner.session.link.robot.port.device.transcript[-1].command


def test_pause_never_lets_a_tick_through_after_its_stop(runner):
    runner.start()
    for _ in range(25):
        wait_for_ticks(runner, 3)
        runner.pause()
        held = runner.session.ticks
        assert runner.state is State.PAUSED
        assert runner.session.link.twin.speeds() == (0, 0)
        assert last_command(runner) == STOP
        assert runner.session.ticks == held
        runner.resume()


def test_single_steps_while_paused(runner):
    runner.start()
    wait_for_ticks(runner, 5)
    runner.pause()
    for _ in range(5):
        before = runner.session.ticks
        runner.step()
        wait_for_ticks(runner, 1)
        runner.pause()  # waits for the step to finish (it holds the gate)
        assert runner.session.ticks == before + 1
        assert runner.session.link.twin.speeds() == (0, 0)


def test_stop_from_another_thread_while_ticking(runner):
    runner.start()
    wait_for_ticks(runner, 10)
    stopper = threading.Thread(target=runner.stop)
    stopper.start()
    stopper.join(5)
    assert runner.join(5)
    assert runner.state is State.FINISHED
    assert last_command(runner) == STOP
    assert runner.session.result.message == "stopped by the user"


def test_snapshot_has_paths_and_rates(runner):
    runner.start()
    wait_for_ticks(runner, 80)
    snap = runner.snapshot()
    assert snap.ticks >= 80 and snap.record is not None
    assert len(snap.odometry_path) > 3 and len(snap.true_path) > 3
    assert snap.rates.run_hz == pytest.approx(16, rel=0.3)  # 9600 baud: about 16 Hz
    assert snap.rates.wall_hz is not None and snap.rates.wall_hz > snap.rates.run_hz
    assert snap.map_image is None


def test_a_failing_controller_ends_the_run_with_its_message(runner):
    avoid = runner.session.levels[0]

    class Broken:
        name, reads = "broken", frozenset()

        def decide(self, inputs):
            raise RuntimeError("boom")

    avoid.controller = Broken()
    runner.start()
    assert runner.join(5)
    assert runner.state is State.FINISHED
    assert "boom" in runner.snapshot().error
    assert last_command(runner) == STOP
