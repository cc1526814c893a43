"""The one run loop: tick at the loop's period, serve commands between ticks, end cleanly.

`exmor run` calls it on the main thread, the window on a worker thread (`launch`); both
run this same code. Between two ticks the loop serves what other threads sent
(exmor.session.loop_commands); while paused it waits for them in wall time, so a pause does
not move the run's clock. However the loop ends (the goal, the time limit, a stop, a
failure, Ctrl-C), the session's end stops the motors and writes the result.
"""

from __future__ import annotations

import logging
import threading
from typing import TYPE_CHECKING

from exmor.session.loop_commands import Command, Inbox, Step
from exmor.session.records import Outcome, RunResult
from exmor.session.snapshots import STEP_DWELL_S, SnapshotBoard

if TYPE_CHECKING:
    from exmor.session.session import Session

log = logging.getLogger(__name__)

PAUSED_WAIT_S = 0.05
"""While paused the loop looks at its state this often (a stop may come without a
command: a signal, the watchdog)."""


class RunLoop:
    """Drives one session; `send` is for any thread, `run` for the loop's own."""

    def __init__(self, session: Session) -> None:
        self.session = session
        self.inbox = Inbox()
        self.thread: threading.Thread | None = None  # the thread in `run`, while it runs
        self.looping = False

    def send(self, command: Command) -> Command:
        """Have `command` served between two ticks; at once, on this thread, when no loop
        runs (or when the loop itself sends it, e.g. from a listener)."""
        if self.looping and threading.current_thread() is not self.thread:
            self.inbox.put(command)
            if not self.looping:  # the loop ended meanwhile: nobody else will serve it
                self._serve_waiting()
        else:
            command.serve(self.session)
        return command

    def publish(self) -> SnapshotBoard:
        """The board on which each tick is published for a window (made on first ask)."""
        session = self.session
        if session.board is None:
            session.board = SnapshotBoard(session)
            session.listeners.append(session.board.on_tick)
        return session.board

    def single_step(self) -> None:
        """From a pause: one tick, let the wheels turn for about one tick, stop again."""
        from exmor.session.session import State

        session = self.session
        if session.state is not State.PAUSED:
            return
        session.resume()
        session.tick_in_loop()
        if session.state is State.RUNNING:
            board = session.board
            session.clock.sleep(board.tick_dt() if board is not None else STEP_DWELL_S)
            session.pause()

    def launch(self) -> threading.Thread:
        """`run()` on a worker thread (the window's way); commands sent from now on are
        served by it."""
        thread = threading.Thread(target=self._run_on_thread, name="exmor-control-loop",
                                  daemon=True)
        self.thread, self.looping = thread, True
        thread.start()
        return thread

    def _run_on_thread(self) -> None:
        try:
            self.run()
        except Exception as exc:  # never let the thread die silently
            log.exception("the control loop failed")
            if self.session.board is not None:
                self.session.board.set_error(f"{type(exc).__name__}: {exc}")

    def run(self, max_ticks: int | None = None) -> RunResult:
        """Tick until the run ends (goal, time limit, stop request, failure, Ctrl-C).

        A stop asked before the start ends the run without a tick (D,0,0 is still sent).
        Ctrl-C (KeyboardInterrupt) at any moment, even while the start waits on the robot,
        ends it as `interrupted`."""
        from exmor.session.session import SessionError, State

        session = self.session
        self.thread, self.looping = threading.current_thread(), True
        try:
            if session.state is State.IDLE:
                if session.stop_request is not None:
                    session.mark_start()
                    session.end(session.stop_outcome, session.stop_request)
                    return session.result
                try:
                    session.start()
                except SessionError:
                    return session.result  # the link failed at once; the result says how
                if session.stop_request is not None:  # asked while the start waited
                    session.state = State.STOPPING
            next_tick = session.clock.now()
            while session.state in (State.RUNNING, State.PAUSED):
                served = self._serve_waiting()  # a pause, a step, new rules ...
                if served:
                    if any(isinstance(command, Step) for command in served):
                        next_tick = session.clock.now()  # the step's wheels turned meanwhile
                    continue
                if session.state is State.PAUSED:
                    self._wait_paused()
                    continue
                try:
                    session.tick_in_loop()
                except SessionError:
                    break
                if max_ticks is not None and session.ticks >= max_ticks:
                    session.end(Outcome.STOPPED, f"stopped after {max_ticks} ticks")
                options = session.options
                period = options.loop.period or options.robot.profile.control_cycle
                if period > 0:
                    next_tick += period
                    session.clock.sleep_until(next_tick)
        except KeyboardInterrupt:
            if not session.started_at:
                session.mark_start()
            session.end(Outcome.INTERRUPTED, "Ctrl-C (SIGINT) stopped the run")
        finally:
            if session.state is State.STOPPING:
                session.end(session.stop_outcome, session.stop_request or "stopped")
            elif session.state is not State.FINISHED:
                session.end(Outcome.STOPPED, "stopped")
            self.looping = False
            self._serve_waiting()  # what came in as the run ended (a late goal, options)
            if session.board is not None:
                session.board.ended()
        return session.result

    def _serve_waiting(self) -> list[Command]:
        """Serve every command waiting now, in order; those served."""
        served = []
        while (command := self.inbox.take()) is not None:
            command.serve(self.session)
            served.append(command)
        return served

    def _wait_paused(self) -> None:
        """Wait (wall time, the run's clock stands still) for a command while paused; the
        loop serves it next."""
        self.inbox.wait(PAUSED_WAIT_S)
