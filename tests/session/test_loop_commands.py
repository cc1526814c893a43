"""Commands to a running session: served by its one loop between two ticks, from any
thread; at once when no loop runs."""

from __future__ import annotations

import threading

from exmor.clock import PacedClock
from exmor.session.loop_commands import Pause, Resume, SetMaxTime
from exmor.session.experiment import Experiment, build_session
from exmor.session.records import Outcome
from exmor.session.session import State


def forward_session():
    return build_session(Experiment(level="forward", max_time=None), clock=PacedClock(None))


def ticked(session, n: int) -> threading.Event:
    done = threading.Event()
    target = session.ticks + n
    session.listeners.append(lambda record: record.tick + 1 >= target and done.set())
    return done


def test_a_time_limit_sent_from_another_thread_ends_the_run_at_the_next_tick():
    with forward_session() as session:
        going = ticked(session, 20)
        session.loop.launch()
        assert going.wait(10)
        session.send(SetMaxTime(0.0)).wait(5)  # already passed
        session.loop.thread.join(10)
        assert session.result.outcome is Outcome.TIME_LIMIT
        assert session.link.robot.port.device.transcript[-1].command == b"D,0,0"
        assert session.runlog is None or session.runlog.settings["max_time"] == 0.0


def test_a_paused_loop_serves_commands_and_its_clock_stands_still():
    with forward_session() as session:
        going = ticked(session, 10)
        session.loop.launch()
        assert going.wait(10)
        session.send(Pause()).wait(5)
        assert session.state is State.PAUSED
        held, now = session.ticks, session.clock.now()
        threading.Event().wait(0.2)  # the loop waits for commands meanwhile
        assert (session.ticks, session.clock.now()) == (held, now)
        more = ticked(session, 5)
        session.send(Resume()).wait(5)
        assert more.wait(10)
        session.stop()
        session.loop.thread.join(10)
        assert session.result.message == "stopped by the user"


def test_without_a_loop_a_command_is_served_at_once_on_the_senders_thread():
    with forward_session() as session:
        command = session.send(SetMaxTime(3.0))
        assert command.wait(0) is None and session.max_time == 3.0
        result = session.run()
        assert result.outcome is Outcome.TIME_LIMIT and result.sim_time >= 3.0
