"""Motion commands and their conversion to the Khepera's wheel speeds (and back, for logs).

Every level speaks in (v, phi): forward speed in mm/s and turn rate in deg/s, positive
turning RIGHT, as the rule language does. Only here does a command become the two integers
a `D,l,r` command sends, so the sign convention and the rounding live in one place.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from exmor import units
from exmor.quick_init import quick_init


@quick_init
@dataclass(frozen=True)
class MotionCommand:
    """What a level asks the robot to do: forward speed and turn rate."""

    v: float = 0.0  # mm/s, negative drives backwards
    phi: float = 0.0  # deg/s, positive turns right (clockwise seen from above)


STOP = MotionCommand()
"""Stand still."""


def wheel_speeds(command: MotionCommand, wheel_base: float, limit: int,
                 wheel_units: units.WheelUnits = units.KHEPERA_I_UNITS) -> tuple[int, int]:
    """The (left, right) wheel speeds, in pulses per 10 ms, that drive `command`.

    A turn rate phi (deg/s, right positive) is omega = -radians(phi) rad/s counter-clockwise;
    the wheels then move at v -/+ omega*B/2 mm/s. When a wheel would exceed `limit` both are
    scaled by the same factor, so the robot drives the same curve, only slower. Then each is
    rounded to the nearest integer, halves away from zero (so mirrored commands give mirrored
    wheels). The result never exceeds `limit` in magnitude. `wheel_units` are the robot
    model's (the Khepera I's unless a robot profile says otherwise).
    """
    most = wheel_units.max_speed_units
    # Every tick passes a plain int and float: those skip the (slow) abstract type checks.
    whole = type(limit) is int or (not isinstance(limit, bool)
                                   and isinstance(limit, numbers.Integral))
    if not whole or not 1 <= limit <= most:
        raise ValueError(f"the wheel speed limit must be a whole number from 1 to {most}, "
                         f"got {limit!r}")
    limit = int(limit)
    if not ((type(wheel_base) is float or isinstance(wheel_base, numbers.Real))
            and math.isfinite(wheel_base) and wheel_base > 0):
        raise ValueError(f"the wheel base must be a positive number of mm, got {wheel_base!r}")
    v, phi = float(command.v), float(command.phi)
    if not (math.isfinite(v) and math.isfinite(phi)):
        raise ValueError(f"a motion command needs finite numbers, got v={v}, phi={phi}")
    left, right = _wheels_in_units(v, phi, wheel_base, wheel_units)
    if not (math.isfinite(left) and math.isfinite(right)):
        # Astronomically large commands overflow; their direction is all that is left after
        # scaling to the limit, so compute it from the command divided by its size.
        size = max(abs(v), abs(phi))
        left, right = _wheels_in_units(v / size, phi / size, wheel_base, wheel_units)
        left, right = _scaled_to(left, right, limit)
    elif max(abs(left), abs(right)) > limit:
        left, right = _scaled_to(left, right, limit)
    return _clamped_round(left, limit), _clamped_round(right, limit)


def command_of_wheels(left: int, right: int, wheel_base: float,
                      wheel_units: units.WheelUnits = units.KHEPERA_I_UNITS) -> MotionCommand:
    """The command that wheel speeds (in the robot's speed units) drive: the inverse of
    `wheel_speeds` up to its rounding and scaling."""
    if not (math.isfinite(wheel_base) and wheel_base > 0):
        raise ValueError(f"the wheel base must be a positive number of mm, got {wheel_base!r}")
    vl = wheel_units.speed_units_to_mm_s(left)
    vr = wheel_units.speed_units_to_mm_s(right)
    omega = (vr - vl) / wheel_base  # rad/s, counter-clockwise
    return MotionCommand((vl + vr) / 2.0, -math.degrees(omega))


def _wheels_in_units(v: float, phi: float, wheel_base: float,
                     wheel_units: units.WheelUnits) -> tuple[float, float]:
    half_difference = -math.radians(phi) * wheel_base / 2.0  # omega * B / 2, mm/s
    return (wheel_units.mm_s_to_speed_units(v - half_difference),
            wheel_units.mm_s_to_speed_units(v + half_difference))


def _scaled_to(left: float, right: float, limit: int) -> tuple[float, float]:
    """Both wheels shrunk by one factor until the faster one runs at `limit`."""
    factor = limit / max(abs(left), abs(right))
    return left * factor, right * factor


def _clamped_round(speed: float, limit: int) -> int:
    """Nearest integer, halves away from zero, never beyond the limit."""
    size = abs(speed)
    whole = math.floor(size)
    rounded = whole + 1 if size - whole >= 0.5 else whole  # exact: no `size + 0.5` error
    return max(-limit, min(limit, rounded if speed >= 0 else -rounded))
