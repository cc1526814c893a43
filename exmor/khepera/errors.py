"""Typed failures of the link, so callers can tell a slow robot from a broken cable."""

from __future__ import annotations


class KheperaError(Exception):
    """Anything that went wrong talking to the robot."""


class LinkTimeout(KheperaError):
    """No complete reply arrived within the timeout (after the allowed retries)."""

    def __init__(self, command: bytes, timeout: float, attempts: int) -> None:
        self.command = command
        self.timeout = timeout
        self.attempts = attempts
        shown = command.decode("ascii", "replace").strip()
        super().__init__(
            f"no reply to {shown!r} within {timeout:g} s ({attempts} attempt"
            f"{'s' if attempts != 1 else ''}); is the robot switched on and the baud rate right?"
        )


class ProtocolError(KheperaError):
    """A reply that is not what the protocol allows; `raw` is the line as received."""

    def __init__(self, message: str, raw: bytes = b"") -> None:
        self.raw = raw
        super().__init__(f"{message} (received {raw!r})" if raw else message)


class ConnectionLost(KheperaError):
    """The port went away: cable pulled, adapter unplugged, or closed under us."""


class RobotReset(KheperaError):
    """The robot restarted during a run (reset button, power dip): it stopped and its
    position counters are zero again, so the odometry of the run is lost."""

    def __init__(self) -> None:
        super().__init__("the robot was reset during the run (its reset button or a dip in "
                         "its power): it stopped and its position counters were cleared")


class UnsupportedCommand(KheperaError):
    """The robot driven has no such command (an e-puck cannot move to a position)."""
