"""The robot driver: one method per protocol command, over any pyserial-like port.

A robot profile (exmor/khepera/profiles.py) says which robot it talks to: its command
table, which letter does what, its reset banner, its sensors' numbering. The methods speak
the robot's units (speed units, encoder pulses or motor steps); the readings come in
ExmoR's sensor order whatever the robot's numbering.

The port may be a `serial.Serial` on a real cable or the twin's simulated port; the
driver cannot tell them apart, which is the point. How one command meets its reply,
strays and retries included, is `exmor.khepera.exchange`.
"""

from __future__ import annotations

from dataclasses import dataclass

import serial

from exmor.khepera.errors import KheperaError, UnsupportedCommand
from exmor.khepera.exchange import MAX_LINES_PER_ATTEMPT, Exchange, PortLike, Trace, log
from exmor.khepera.profiles import KHEPERA_1

__all__ = ["MAX_LINES_PER_ATTEMPT", "RESET_BANNER", "Khepera", "MotionStatus", "PortLike",
           "Trace", "WheelStatus"]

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


RESET_BANNER = KHEPERA_1.banner_marker
"""A Khepera prints its BIOS version when it starts (power-up, reset button, a power dip):
such a line in place of a reply means the robot restarted (each profile names its own)."""


class Khepera(Exchange):
    """A robot (a Khepera I unless `profile` says otherwise) reached through `port`.

    Use it as a context manager: leaving the block, normally or by an exception, stops the
    motors (`D,0,0`) if the link still allows it, then closes the port.
    """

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

    def link_counts(self) -> dict[str, int]:
        """The link's tallies, for a run's result: how often the driver had to work."""
        return {"exchanges": self.exchanges, "retried": self.retried, "stray": self.stray,
                "doubtful": self.doubtful, "resets": self.resets}

    @property
    def connected(self) -> bool:
        return not (self._lost or self._closed)

    # -- one method per command, in the robot's units --------------------------------

    def _letter(self, verb: str, what: str, instead: str = "") -> str:
        """The letter that does `verb` on this robot; UnsupportedCommand when none does."""
        letter = getattr(self.verbs, verb)
        if letter is None:
            raise UnsupportedCommand(f"{self.profile.title} has no command to {what}"
                                     + (f"; {instead}" if instead else ""))
        return letter

    def set_speed_pid(self, kp: int, ki: int, kd: int) -> None:
        """A on a Khepera: speed controller gains (robot defaults 3800, 800, 100)."""
        self.command(self._letter("speed_pid", "set the speed controller's gains"), kp, ki, kd)

    def version(self) -> tuple[str, ...]:
        """B on a Khepera: (BIOS version, protocol version); V on an e-puck: (firmware,
        hardware) lines."""
        return tuple(self.command(self.verbs.version))

    def move_to(self, left: int, right: int) -> None:
        """C on a Khepera: drive the wheels to absolute positions (pulses), following the
        J profile."""
        self.command(self._letter("move_to", "move the wheels to a position",
                                  "drive with set_speed and read the counters instead"),
                     left, right)

    def set_speed(self, left: int, right: int) -> None:
        """D: wheel speeds in the robot's units (a Khepera's pulses per 10 ms, ±127, one
        unit 8.33 mm/s on a Khepera I; an e-puck's steps per second)."""
        self.command(self.verbs.set_speed, left, right)

    def stop(self) -> None:
        """D,0,0."""
        self.command(self.verbs.set_speed, 0, 0)

    def speed(self) -> tuple[int, int]:
        """E: the wheel speeds (a Khepera measures them; an e-puck repeats those set)."""
        left, right = self.command(self.verbs.read_speed)
        return left, right

    def set_position_pid(self, kp: int, ki: int, kd: int) -> None:
        """F on a Khepera: position controller gains (robot defaults 3000, 20, 4000)."""
        self.command(self._letter("position_pid", "set the position controller's gains"),
                     kp, ki, kd)

    def set_position(self, left: int = 0, right: int = 0) -> None:
        """G on a Khepera, P on an e-puck: preset the counters; `set_position()` resets
        odometry."""
        self.command(self.verbs.set_counters, left, right)

    def position(self) -> tuple[int, int]:
        """H on a Khepera, Q on an e-puck: the wheel counters (pulses, or motor steps),
        running on where the robot's own counters wrap."""
        left, right = self.command(self.verbs.read_counters)
        return left, right

    def analog(self, channel: int) -> int:
        """I on a Khepera: one 10-bit A/D channel."""
        (value,) = self.command(self._letter("analog", "read an A/D channel"), channel)
        return value

    def set_profile(self, max_left: int, acc_left: int, max_right: int, acc_right: int) -> None:
        """J on a Khepera: speed and acceleration limits for position mode (defaults 20,
        64, 20, 64)."""
        self.command(self._letter("set_profile", "set a position-mode profile"),
                     max_left, acc_left, max_right, acc_right)

    def motion_status(self) -> MotionStatus:
        """K on a Khepera: whether each wheel is on target, its control mode and its
        position error."""
        tl, ml, el, tr, mr, er = self.command(
            self._letter("motion_status", "report the motion controller's status"))
        return MotionStatus(WheelStatus(bool(tl), ml, el), WheelStatus(bool(tr), mr, er))

    def set_led(self, led: int, action: int) -> None:
        """L: an LED (a Khepera's 0 or 1, an e-puck's ring LED 0..7, 8 for all); action 0
        off, 1 on, 2 toggle (a toggle is never resent)."""
        self.command(self.verbs.led, led, action)

    def proximity(self) -> tuple[int, ...]:
        """N: the eight reflected-light values in ExmoR's sensor order, 0 (nothing) up to
        the profile's proximity_max (touching)."""
        return self.profile.in_sensor_order(self.command(self.verbs.proximity))

    def ambient(self) -> tuple[int, ...]:
        """O: the eight ambient light values in ExmoR's sensor order (lower is brighter)."""
        return self.profile.in_sensor_order(self.command(self.verbs.ambient))
