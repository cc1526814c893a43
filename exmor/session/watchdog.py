"""The watchdog: stops the robot when the control loop stalls.

A controller that hangs (a plugin's endless loop, a debugger stop, a machine that froze for
a moment) would leave a real robot driving on with its last command. While a run goes and
the last command moved the wheels, a small thread checks that a new command was sent within
`limit` seconds of wall time; when none was, it stops the motors itself (the levels decide
without the session's lock, so it can) and asks the run to end, saying why. A command the
stalled loop sends afterwards is not sent: the run is already stopping.
"""

from __future__ import annotations

import threading
import time
from typing import Protocol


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
