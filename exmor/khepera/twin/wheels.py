"""One wheel of the twin: an ideal speed loop or a trapezoidal position profile, and its
encoder, in the robot's units (encoder pulses or motor steps, 10 ms ticks).

A speed unit is the robot's own (`WheelUnits.pulses_per_second_per_unit`): a Khepera's is
one pulse per tick, an e-puck's one step per second. The position profile (the Khepera's
`C` and `J`) works in pulses per tick, which only a robot whose speed unit is one pulse
per tick has."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from exmor.units import KHEPERA_I_UNITS, WheelUnits

TICK_S = 0.01
"""Length of one physics tick, s (the unit of Khepera speeds)."""

DEFAULT_PROFILE = (20, 64)
"""J defaults: max speed (pulses/10 ms) and acceleration (units of 3.125 mm/s^2)."""

SPEED_MODE, POSITION_MODE = 1, 0
"""Mode numbers as `K` reports them."""


def round_half_up(value: float) -> int:
    """Nearest integer, halves upwards, the same rule for negative counts."""
    return math.floor(value + 0.5)


@dataclass
class WheelController:
    """One wheel: an ideal speed loop, or a trapezoidal position profile; its encoder.

    Units are the robot's: pulses, ticks, its speed unit (in position mode, pulses per
    tick). `position` is the encoder's exact (float) count.
    """

    mode: int = SPEED_MODE
    speed: float = 0.0  # held for the rest of the current tick
    commanded_speed: float = 0.0
    target: float = 0.0
    position: float = 0.0
    max_speed: float = DEFAULT_PROFILE[0]
    units: WheelUnits = KHEPERA_I_UNITS  # the robot model's (speed limit, J's unit)
    acceleration: float = field(init=False)  # pulses per tick per tick; J's default first
    _arrives: bool = False  # this tick ends exactly on the target
    pulses_per_tick: float = field(init=False)  # per speed unit: exactly 1.0 on a Khepera

    def __post_init__(self) -> None:
        self.pulses_per_tick = self.units.pulses_per_second_per_unit * TICK_S
        # A robot without position mode (no J unit) never uses an acceleration.
        self.acceleration = (_per_tick2(DEFAULT_PROFILE[1], self.units)
                             if self.has_position_mode else 0.0)

    @property
    def has_position_mode(self) -> bool:
        """Whether this robot has the Khepera's position mode (`C`, `J`)."""
        return self.units.accel_unit_mm_s2 is not None and self.pulses_per_tick == 1.0

    def set_speed(self, speed: int) -> None:
        self.mode = SPEED_MODE
        limit = self.units.max_speed_units
        self.commanded_speed = float(max(-limit, min(limit, speed)))
        self.speed = self.commanded_speed
        self._arrives = False

    def set_target(self, target: int) -> None:
        """Position mode: the profile takes over when the next tick starts."""
        self._need_position_mode()
        self.mode = POSITION_MODE
        self.target = float(target)
        self._arrives = False

    def set_profile(self, max_speed: int, acceleration: int) -> None:
        """J values; values below 1 are taken as 1 so that a wheel can always stop."""
        self._need_position_mode()
        self.max_speed = float(max(1, max_speed))
        self.acceleration = _per_tick2(max(1, acceleration), self.units)

    def _need_position_mode(self) -> None:
        if not self.has_position_mode:
            raise ValueError("this robot has no position mode (no C or J command)")

    def set_position(self, position: int) -> None:
        self.position = float(position)
        self._arrives = False

    def start_tick(self) -> None:
        """Choose the speed for the tick that begins now."""
        self._arrives = False
        if self.mode == SPEED_MODE:
            self.speed = self.commanded_speed
            return
        remaining = self.target - self.position
        a = self.acceleration
        wanted = math.copysign(min(self.max_speed, _braking_speed(abs(remaining), a)),
                               remaining)
        self.speed = max(self.speed - a, min(self.speed + a, wanted))
        self._arrives = remaining != 0.0 and self.speed == wanted == remaining

    def run(self, ticks: float) -> None:
        # In position mode pulses_per_tick is 1.0: the profile's speed is pulses per tick.
        self.position += self.speed * self.pulses_per_tick * ticks

    def end_tick(self) -> None:
        if self._arrives:
            self.position = self.target  # no rounding drift: the profile ends on the target
            self._arrives = False

    @property
    def on_target(self) -> bool:
        if self.mode == SPEED_MODE:
            return True  # the ideal speed loop is always at its set point
        return self.position == self.target

    @property
    def error(self) -> int:
        if self.mode == SPEED_MODE:
            return 0
        return round_half_up(self.target - self.position)


def _per_tick2(acceleration: int, units: WheelUnits) -> float:
    """A J acceleration in pulses per tick per tick."""
    return acceleration * units.accel_unit_mm_s2 / units.mm_per_pulse * TICK_S**2


def _braking_speed(distance: float, a: float) -> float:
    """Fastest speed (pulses/tick) from which ticks at v, v-a, v-2a... stop within `distance`.

    With n such ticks the distance is n*v - a*n*(n-1)/2; n follows from the distance.
    The last tick then covers exactly what is left, so the wheel stops on the target.
    """
    if distance <= 0.0:
        return 0.0
    n = max(1, math.ceil((math.sqrt(1.0 + 8.0 * distance / a) - 1.0) / 2.0 - 1e-12))
    return distance / n + a * (n - 1) / 2.0
