"""What the wheels can drive: the outputs `v` and `phi` a Khepera I holds.

A command (v, phi) becomes two whole wheel speeds in units of 8.33 mm/s; when the faster
wheel would exceed the speed limit (the options' `motor.speed_limit`, 20 units by
default), both wheels are scaled down by one factor, so the robot drives the same curve,
only slower (exmor.behaviours.command.wheel_speeds). The checker warns about an outcome
that asks for more, so that `v=9999` is not silently a 167 mm/s drive.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from exmor import units

ROUNDING_SLACK = 0.5
"""Wheel speeds are rounded to whole units anyway: asking for up to half a unit more than
the limit changes nothing a student could see."""


@dataclass(frozen=True)
class OutputLimits:
    """The fastest wheel speed sent (speed units) and the distance between the wheels."""

    speed_limit: int = 20  # speed units, as the options' motor.speed_limit
    wheel_base: float = 53.0  # mm, as the options' robot.wheel_base
    wheel_units: units.WheelUnits = units.KHEPERA_I_UNITS  # the robot model's
    limit_note: str = ""  # how the limit came about, when it is not the option as written
    sensor_max: int = 1023  # the robot's largest proximity or ambient reading

    @property
    def max_speed(self) -> float:
        """The fastest straight drive, mm/s."""
        return self.wheel_units.speed_units_to_mm_s(self.speed_limit)

    @property
    def max_turn(self) -> float:
        """The fastest turn on the spot, deg/s."""
        return math.degrees(self.max_speed / (self.wheel_base / 2.0))

    def fastest_wheel(self, v: float, phi: float) -> float:
        """The speed of the faster wheel for (v, phi), in speed units (not rounded)."""
        half_difference = abs(math.radians(phi)) * self.wheel_base / 2.0
        return self.wheel_units.mm_s_to_speed_units(abs(v) + half_difference)

    def excess(self, v: float, phi: float) -> float | None:
        """The share of the command the wheels can drive (below 1) when (v, phi) is beyond
        the limit; None when the wheels drive it as written (up to rounding)."""
        fastest = self.fastest_wheel(v, phi)
        if fastest <= self.speed_limit + ROUNDING_SLACK:
            return None
        return self.speed_limit / fastest


DEFAULT_LIMITS = OutputLimits()
"""The limits of the default options (20 units, 53 mm between the wheels)."""
