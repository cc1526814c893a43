"""A session's states and the error a failed tick raises (apart from the session, so that a
window or a loop can name them without the tick's machinery)."""

from __future__ import annotations

from enum import Enum


class State(str, Enum):
    IDLE = "idle"
    RUNNING = "running"
    PAUSED = "paused"
    STOPPING = "stopping"
    FINISHED = "finished"


class SessionError(RuntimeError):
    """A tick could not be completed; the motors have been stopped."""
