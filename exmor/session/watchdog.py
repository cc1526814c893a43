"""The watchdog: stops the robot when the control loop stalls.

A controller that hangs (a plugin's endless loop, a debugger stop, a machine that froze for
a moment) would leave a real robot driving on with its last command. While a run goes and
the last command moved the wheels, a small thread checks that a new command was sent within
`limit` seconds of wall time; when none was, it stops the motors itself (the levels decide
without the session's lock, so it can) and asks the run to end, saying why. A command the
stalled loop sends afterwards is not sent: the run is already stopping.
"""

from __future__ import annotations

import logging
import threading
import time
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from exmor.session.session import Session

log = logging.getLogger(__name__)


class Watched(Protocol):
    """What the watchdog needs of a session."""

    def watchdog_due(self, now: float, limit: float) -> bool: ...

    def watchdog_trip(self, stalled_for: float) -> None: ...


class Watchdog:
    """Checks `watched` every `limit / 4` seconds on a daemon thread until `close()`."""

    def __init__(self, watched: Watched, limit: float) -> None:
        if not limit > 0:
            raise ValueError(f"the watchdog's limit must be positive, got {limit}")
        self.watched = watched
        self.limit = float(limit)
        self.tripped = False
        self._closed = threading.Event()
        self._thread = threading.Thread(target=self._watch, name="exmor-watchdog",
                                        daemon=True)
        self._thread.start()

    def _watch(self) -> None:
        while not self._closed.wait(self.limit / 4):
            now = time.monotonic()
            if self.watched.watchdog_due(now, self.limit):
                self.tripped = True
                self.watched.watchdog_trip(self.limit)
                return

    def close(self) -> None:
        self._closed.set()
        if self._thread is not threading.current_thread():
            self._thread.join(timeout=1.0)


class SessionWatch:
    """What the watchdog watches of a session, and how it stops one (from its thread)."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def watchdog_due(self, now: float, limit: float) -> bool:
        """Whether the loop stalled: running, the wheels moving, and no command for `limit`
        seconds of wall time. A clock without a wall-time pace (the twin as fast as
        possible, or purely simulated) has no stall to fear: the twin does not move while
        the loop is stuck."""
        from exmor.session.session import State

        session = self.session
        if getattr(session.clock, "rate", None) is None:
            return False
        command = session.command
        moving = command.v != 0 or command.phi != 0
        return session.state is State.RUNNING and moving \
            and now - session.last_command_wall > limit

    def watchdog_trip(self, stalled_for: float) -> None:
        """Stop the motors now and end the run: the control loop stalled. One message,
        true either way: whether the robot confirmed the stop or not."""
        session = self.session
        stalled = (f"the control loop sent no command for {stalled_for:g} s (a controller "
                   "or level hung?)")
        session.request_stop(f"the watchdog stopped the robot: {stalled}")
        problem = session.send_stop()
        if problem is None:
            log.warning("watchdog: %s; the motors were stopped", stalled)
        else:
            session.stop_request = (f"the watchdog tried to stop the robot: {stalled}; but "
                                    f"could not stop the motors: {problem}")
            log.warning("watchdog: %s; could not stop the motors: %s", stalled, problem)
