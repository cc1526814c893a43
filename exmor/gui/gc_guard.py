"""Garbage collection on the GUI thread only.

The control loop runs on a worker thread. If Python's cyclic collector happens to run
there, it may destroy Qt wrappers (of closed windows, dialogs, images) off the thread that
owns them, which crashes Qt. While a window is open, automatic collection is switched off
and a timer collects on the GUI thread instead.

Every collection holds the GIL, which the loop needs. The youngest generation (where
nearly all cycles die) is collected four times a second, the middle one every 5 s, and the
whole heap only once a minute: a full collection walks every object of both threads (about
30 ms here), and doing it every few seconds took more from a free-running loop than all
the window's drawing.
"""

from __future__ import annotations

import gc

MIDDLE_EVERY = 20
"""The middle generation is collected at every 20th tick of the timer (5 s at 250 ms)."""

FULL_EVERY = 240
"""The whole heap at every 240th tick (a minute at 250 ms)."""

from PySide6.QtCore import QObject, QTimer

_users = 0
_was_enabled = True


class MainThreadCollector(QObject):
    """Collects garbage from the GUI thread's event loop while it lives."""

    def __init__(self, parent: QObject, interval_ms: int = 250) -> None:
        super().__init__(parent)
        global _users, _was_enabled
        if _users == 0:
            _was_enabled = gc.isenabled()
            gc.disable()
        _users += 1
        self._ticks = 0
        self._timer = QTimer(self)
        self._timer.timeout.connect(self._collect)
        self._timer.start(interval_ms)
        self._released = False

    def _collect(self) -> None:
        self._ticks += 1
        if self._ticks % FULL_EVERY == 0:
            gc.collect(2)
        elif self._ticks % MIDDLE_EVERY == 0:
            gc.collect(1)
        else:
            gc.collect(0)

    def release(self) -> None:
        """Give automatic collection back (when the window closes)."""
        global _users
        if self._released:
            return
        self._released = True
        self._timer.stop()
        _users -= 1
        if _users == 0:
            gc.collect()
            if _was_enabled:
                gc.enable()
