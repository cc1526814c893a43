"""A longer GIL switch interval while a window is open.

The control loop's thread and the GUI thread share one interpreter. CPython makes a thread
that holds the GIL give it up after the switch interval whenever another thread waits for
it; at the default 5 ms, a GUI thread that wakes for a frame, a timer or a click keeps
breaking into a loop that runs as fast as it can, and each switch costs the loop more than
the GUI's own work (the benchmark measured the loop at 82 % of its headless rate at 5 ms,
90 % at 20 ms). At 20 ms the GUI still gets the GIL within 20 ms of asking, which a person
does not notice; a paced loop sleeps most of the time and is not affected either way.
"""

from __future__ import annotations

import sys

WINDOW_SWITCH_INTERVAL_S = 0.02

_users = 0
_previous = sys.getswitchinterval()


def acquire() -> None:
    """A window opens: use the longer interval (nested windows share it)."""
    global _users, _previous
    if _users == 0:
        _previous = sys.getswitchinterval()
        sys.setswitchinterval(WINDOW_SWITCH_INTERVAL_S)
    _users += 1


def release() -> None:
    """A window closed: the interval goes back once the last one has."""
    global _users
    if _users == 0:
        return
    _users -= 1
    if _users == 0:
        sys.setswitchinterval(_previous)
