"""The window's handle on a session that runs on its worker thread: commands out,
snapshots in.

The session owns the loop (exmor.session.loop): `start` launches it on a worker thread,
and every button press after that is a command the loop serves between two ticks
(exmor.session.loop_commands), so nothing the window asks lands in the middle of a tick and
the window never waits on the robot for longer than a tick. What the window draws comes
from the session's snapshot board, pulled by a timer at the window's own pace. A stop is
not queued: its `D,0,0` goes out at once. Nothing in this module imports Qt.
"""

from __future__ import annotations

import logging
import threading
from typing import Any

from exmor.session.loop_commands import Command, NotServed, Pause, Resume, Step
from exmor.session.session import Session, SessionError, State
from exmor.session.snapshots import MAP_IMAGE_EVERY_S, Rates, Snapshot

__all__ = ["MAP_IMAGE_EVERY_S", "Rates", "SessionRunner", "Snapshot"]

log = logging.getLogger(__name__)

COMMAND_WAIT_S = 5.0
"""How long the window waits for the loop to serve a command before it gives up waiting
(the loop is stuck in a controller: the command is served when it comes back)."""


class SessionRunner:
    """Sends the window's commands to one session; every public method is for the GUI
    thread."""

    def __init__(self, session: Session) -> None:
        self.session = session
        self.board = session.loop.publish()
        self._thread: threading.Thread | None = None

    @property
    def state(self) -> State:
        return self.session.state

    @property
    def alive(self) -> bool:
        """Whether the loop thread still runs."""
        return self._thread is not None and self._thread.is_alive()

    @property
    def map_every_s(self) -> float:
        return self.board.map_every_s

    @map_every_s.setter
    def map_every_s(self, seconds: float) -> None:  # longer while the loop runs free
        self.board.map_every_s = seconds

    def ask(self, command: Command) -> Any:
        """Send `command` and wait for its answer; NotServed when the loop is stuck."""
        return self.session.send(command).wait(COMMAND_WAIT_S)

    def start(self) -> None:
        """Start the run (or resume a paused one)."""
        state = self.session.state
        if state is State.IDLE:
            if self._begin():  # G,0,0 here, so that a stop right after start is seen
                self._launch()
        elif state is State.PAUSED:
            self.resume()

    def _begin(self) -> bool:
        """Start the session; False (the snapshot says why) when no robot answered."""
        try:
            self.session.start()
        except SessionError as exc:
            self.board.set_error(str(exc))
            return False
        return True

    def _launch(self) -> None:
        self._thread = self.session.loop.launch()

    def pause(self) -> None:
        """Stop the motors between two ticks and hold."""
        try:
            self.ask(Pause())
        except NotServed as exc:  # the loop hangs in a tick: stop the motors all the same
            log.warning("%s", exc)
            self.session.halt()

    def resume(self) -> None:
        self._ask_quietly(Resume())

    def step(self) -> None:
        """One tick, then the motors stop again: from idle (the run starts paused) or
        paused; ignored while running."""
        session = self.session
        if session.state is State.IDLE:
            if not self._begin():
                return
            session.pause()  # no loop yet: at once
        if session.state is not State.PAUSED:
            return
        if self._thread is None:
            self._launch()
        session.send(Step())

    def stop(self, reason: str = "stopped by the user") -> None:
        """End the run and stop the motors now, even while the loop thread ticks."""
        self.session.stop(reason)

    def join(self, timeout: float | None = None) -> bool:
        """Wait for the loop thread to end; True when it has (or never started)."""
        if self._thread is not None:
            self._thread.join(timeout)
            return not self._thread.is_alive()
        return True

    def close(self, reason: str = "the window was closed") -> None:
        """Stop the run and the motors, end the thread, close the link; a run still going
        ends with `reason` (its result and log say why it ended)."""
        self.stop(reason)
        if not self.join(5.0):
            log.warning("the control loop did not end within 5 s")
        self.session.close()

    def snapshot(self) -> Snapshot:
        """The latest state, safe to read from the GUI thread."""
        return self.board.snapshot()

    def set_error(self, message: str) -> None:
        self.board.set_error(message)

    def _ask_quietly(self, command: Command) -> None:
        try:
            self.ask(command)
        except NotServed as exc:
            log.warning("%s", exc)
