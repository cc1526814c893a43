"""The Khepera I driver: one method per protocol command, over any pyserial-like port.

The port may be a `serial.Serial` on a real cable or the twin's simulated port; the
driver cannot tell them apart, which is the point. It keeps strictly one command in
flight, drains stale input before each command, and retries a bounded number of times
when a reply is missing or belongs to another command (a late reply, a reset banner).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import serial

from exmor.khepera import protocol
from exmor.khepera.errors import ConnectionLost, KheperaError, LinkTimeout, ProtocolError

log = logging.getLogger(__name__)


class PortLike(Protocol):
    """What the driver needs of a port; `serial.Serial` and the twin's port both fit."""

    timeout: float | None

    def write(self, data: bytes) -> int | None: ...

    def read_until(self, expected: bytes = b"\n", size: int | None = None) -> bytes: ...

    def reset_input_buffer(self) -> None: ...

    def close(self) -> None: ...


@dataclass(frozen=True)
class WheelStatus:
    """One wheel's motion controller state, from the `K` command."""

    on_target: bool
    mode: int  # 0 position control, 1 speed control
    error: int  # position error, pulses


@dataclass(frozen=True)
class MotionStatus:
    left: WheelStatus
    right: WheelStatus


Trace = Callable[[bytes, bytes | None], None]
"""Called after each exchange with the command sent and the reply line (None: none came)."""


RESET_BANNER = b"BIOS"
"""A Khepera prints its BIOS version when it starts (power-up, reset button, a power dip):
such a line in place of a reply means the robot restarted."""


class Khepera:
    """A Khepera I reached through `port`.

    Use it as a context manager: leaving the block, normally or by an exception, stops the
    motors (`D,0,0`) if the link still allows it, then closes the port.
    """

    def __init__(
        self,
        port: PortLike,
        *,
        timeout: float = 0.5,
        retries: int = 2,
        terminator: bytes = b"\n",
        trace: Trace | None = None,
    ) -> None:
        if timeout <= 0:
            raise ValueError(f"timeout must be positive, got {timeout}")
        if retries < 0:
            raise ValueError(f"retries must be 0 or more, got {retries}")
        if terminator not in (b"\n", b"\r", b"\r\n"):
            raise ValueError(f"terminator must be LF, CR or CRLF, got {terminator!r}")
        self.port = port
        self.timeout = timeout
        self.retries = retries
        self.terminator = terminator
        self.trace = trace
        self.exchanges = 0
        self.retried = 0
        self.resets = 0  # reset banners seen: the robot restarted (counters cleared, stopped)
        self._lost = False
        self._closed = False
        port.timeout = timeout

    # -- the exchange ---------------------------------------------------------------

    def command(self, letter: str, *args: int) -> tuple[Any, ...]:
        """Send one command and return the values of its reply.

        Raises LinkTimeout when no reply came after the retries, ProtocolError (with the
        raw line) when replies kept being wrong, ConnectionLost when the port failed.
        """
        if self._closed:
            raise ConnectionLost("the link is closed")
        if self._lost:
            raise ConnectionLost("the connection to the robot was lost earlier")
        data = protocol.encode_command(letter, *args, terminator=self.terminator)
        # Toggling an LED is the one command that is not idempotent: never resend it.
        attempts_allowed = 1 if (letter == "L" and args[1] == 2) else 1 + self.retries
        last_bad: ProtocolError | None = None
        for attempt in range(attempts_allowed):
            if attempt:
                self.retried += 1
            self._drain()
            self._io(self.port.write, data)
            line = self._read_line()
            self.exchanges += 1
            if self.trace is not None:
                self.trace(data, line)
            if line is None:
                last_bad = None
                log.debug("no reply to %r (attempt %d)", data, attempt + 1)
                continue
            try:
                return protocol.parse_reply(letter, line)
            except ProtocolError as exc:
                self._note_banner(line)
                last_bad = exc
                log.debug("bad reply to %r: %r (attempt %d)", data, line, attempt + 1)
        if last_bad is not None:
            raise last_bad
        raise LinkTimeout(data, self.timeout, attempts_allowed)

    def _drain(self) -> None:
        """Throw away what arrived unasked (a late reply, the rest of a banner) before a
        command, noting a reset banner among it."""
        waiting = getattr(self.port, "in_waiting", 0)
        if isinstance(waiting, int) and waiting > 0:
            self._note_banner(self._io(self.port.read, waiting))
        self._io(self.port.reset_input_buffer)

    def _note_banner(self, data: bytes) -> None:
        if RESET_BANNER in data.upper():
            self.resets += 1  # the robot restarted; the caller decides what that means
            log.warning("the robot sent its reset banner: %r", data)

    def _read_line(self) -> bytes | None:
        """The next non-empty line, or None when the timeout passed first."""
        while True:
            line = self._io(self.port.read_until, b"\n")
            if not line or not line.endswith(b"\n"):
                return None  # timeout, possibly with a partial line
            if line.strip(b"\r\n\0"):
                return line

    def _io(self, fn: Callable[..., Any], *args: Any) -> Any:
        try:
            return fn(*args)
        except (serial.SerialException, OSError) as exc:
            self._lost = True
            raise ConnectionLost(f"connection to the robot lost: {exc}") from exc

    # -- lifetime -------------------------------------------------------------------

    def close(self) -> None:
        """Stop the motors if the link allows it, then close the port (idempotent)."""
        if self._closed:
            return
        try:
            if not self._lost:
                self.stop()
        except KheperaError as exc:
            log.warning("could not stop the motors while closing: %s", exc)
        finally:
            self._closed = True
            try:
                self.port.close()
            except (serial.SerialException, OSError) as exc:
                log.warning("closing the port failed: %s", exc)

    def __enter__(self) -> Khepera:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    @property
    def connected(self) -> bool:
        return not (self._lost or self._closed)

    # -- one method per command, in the robot's units --------------------------------

    def set_speed_pid(self, kp: int, ki: int, kd: int) -> None:
        """A: speed controller gains (robot defaults 3800, 800, 100)."""
        self.command("A", kp, ki, kd)

    def version(self) -> tuple[str, str]:
        """B: (BIOS version, protocol version)."""
        bios, proto = self.command("B")
        return bios, proto

    def move_to(self, left: int, right: int) -> None:
        """C: drive the wheels to absolute positions (pulses), following the J profile."""
        self.command("C", left, right)

    def set_speed(self, left: int, right: int) -> None:
        """D: wheel speeds in pulses per 10 ms (±127; 1 unit = 8.33 mm/s)."""
        self.command("D", left, right)

    def stop(self) -> None:
        """D,0,0."""
        self.command("D", 0, 0)

    def speed(self) -> tuple[int, int]:
        """E: instantaneous wheel speeds, pulses per 10 ms."""
        left, right = self.command("E")
        return left, right

    def set_position_pid(self, kp: int, ki: int, kd: int) -> None:
        """F: position controller gains (robot defaults 3000, 20, 4000)."""
        self.command("F", kp, ki, kd)

    def set_position(self, left: int = 0, right: int = 0) -> None:
        """G: preset the position counters; `set_position()` resets odometry."""
        self.command("G", left, right)

    def position(self) -> tuple[int, int]:
        """H: the wheel position counters, pulses (1/12 mm)."""
        left, right = self.command("H")
        return left, right

    def analog(self, channel: int) -> int:
        """I: one 10-bit A/D channel."""
        (value,) = self.command("I", channel)
        return value

    def set_profile(self, max_left: int, acc_left: int, max_right: int, acc_right: int) -> None:
        """J: speed and acceleration limits for position mode (defaults 20, 64, 20, 64)."""
        self.command("J", max_left, acc_left, max_right, acc_right)

    def motion_status(self) -> MotionStatus:
        """K: whether each wheel is on target, its control mode and its position error."""
        tl, ml, el, tr, mr, er = self.command("K")
        return MotionStatus(WheelStatus(bool(tl), ml, el), WheelStatus(bool(tr), mr, er))

    def set_led(self, led: int, action: int) -> None:
        """L: LED 0 or 1; action 0 off, 1 on, 2 toggle (a toggle is never resent)."""
        self.command("L", led, action)

    def proximity(self) -> tuple[int, ...]:
        """N: the eight reflected-light values, 0 (nothing) .. 1023 (touching)."""
        return self.command("N")

    def ambient(self) -> tuple[int, ...]:
        """O: the eight ambient light values (about 500 dark, lower is brighter)."""
        return self.command("O")
