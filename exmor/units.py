"""The Khepera's units and the conversions between them and SI-ish units.

Encoder: one pulse is 1/12 mm of wheel travel. Speed: one unit is one pulse per 10 ms,
so 8.33 mm/s. Acceleration (the `J` profile): about 3.125 mm/s^2 per unit.
"""

from __future__ import annotations

from dataclasses import dataclass

MM_PER_PULSE: float = 1.0 / 12.0
"""Wheel travel of one encoder pulse, mm."""

SPEED_UNIT_MM_S: float = 100.0 * MM_PER_PULSE
"""One speed unit (pulse per 10 ms) in mm/s: 8.333..."""

ACCEL_UNIT_MM_S2: float = 3.125
"""One acceleration unit of the `J` command in mm/s^2."""

MAX_SPEED_UNITS: int = 127
"""Largest wheel speed the protocol accepts, in pulses per 10 ms (about 1 m/s)."""

BITS_PER_CHAR: int = 11
"""Start bit, 8 data bits, 2 stop bits (8N2)."""

KHEPERA_BAUD_RATES: tuple[int, ...] = (9600, 19200, 38400)
"""Rates a Khepera I supports (jumpers); a Khepera II adds 57600 and 115200."""


def pulses_to_mm(pulses: float) -> float:
    return pulses * MM_PER_PULSE


def mm_to_pulses(mm: float) -> float:
    return mm / MM_PER_PULSE


def speed_units_to_mm_s(units: float) -> float:
    return units * SPEED_UNIT_MM_S


def mm_s_to_speed_units(mm_s: float) -> float:
    return mm_s / SPEED_UNIT_MM_S


def wire_seconds(n_chars: int, baud: int, bits_per_char: int = BITS_PER_CHAR) -> float:
    """Time that `n_chars` characters take on the cable at `baud` (8N2 framing unless
    `bits_per_char` says otherwise: 10 for 8N1)."""
    if baud <= 0:
        return 0.0
    return n_chars * bits_per_char / baud


@dataclass(frozen=True)
class WheelUnits:
    """One robot model's wheel units: its encoder step, its speed unit, its speed limit.

    A speed unit is `pulses_per_second_per_unit` encoder pulses per second (100 on a
    Khepera: one pulse per 10 ms). The Khepera I's are the module's constants; other
    models (robot profiles, exmor/khepera/profiles.py) bring their own.
    """

    mm_per_pulse: float
    pulses_per_second_per_unit: float
    max_speed_units: int
    accel_unit_mm_s2: float | None = None  # the J profile's unit (None: no position mode)

    def __post_init__(self) -> None:
        if not (self.mm_per_pulse > 0 and self.pulses_per_second_per_unit > 0
                and self.max_speed_units >= 1):
            raise ValueError(f"wheel units need a positive step, speed unit and limit: {self}")

    @property
    def speed_unit_mm_s(self) -> float:
        """One speed unit in mm/s."""
        return self.pulses_per_second_per_unit * self.mm_per_pulse

    def speed_units_to_mm_s(self, speed: float) -> float:
        return speed * self.speed_unit_mm_s

    def mm_s_to_speed_units(self, mm_s: float) -> float:
        return mm_s / self.speed_unit_mm_s


KHEPERA_I_UNITS = WheelUnits(MM_PER_PULSE, 100.0, MAX_SPEED_UNITS, ACCEL_UNIT_MM_S2)
"""The Khepera I's: 1/12 mm per pulse, one pulse per 10 ms per unit (8.33 mm/s), 127."""
