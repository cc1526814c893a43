"""Each robot's IR response, as plain numbers: what the twin's sensors answer, and why.

A robot profile (profiles.py) names one of these; the twin (twin/infrared.py) builds its
eight sensors from it: the curve's shape, each sensor's reading of a white wall 40 mm
ahead under each light, the ambient light levels and the noise. Only data lives here (no
numpy, nothing of the twin), so that a profile can carry it. Where each figure comes
from: docs/twin.md ("IR proximity") and docs/robots.md.
"""

from __future__ import annotations

from dataclasses import dataclass

from exmor.body import SENSOR_COUNT

TABLE_1: dict[str, tuple[int, ...]] = {
    "darkness": (232, 579, 437, 250, 2, 748, 692, 705),
    "daylight": (352, 689, 534, 352, 13, 848, 795, 799),
}
"""The paper's Table 1: the Khepera I's sensors 0..7 at 40 mm from a white wall, head-on."""


@dataclass(frozen=True)
class InfraredResponse:
    """One robot's IR sensors: reflected light (`N`) and ambient light (`O`).

    The curve is the reflected signal of a white wall seen head-on along one ray, against
    distance: any scale (the 40 mm readings set each sensor's gain), strictly decreasing,
    ending at 0 where the sensor sees nothing any more.
    """

    curve_mm: tuple[float, ...]  # distances of the curve's points, mm, increasing from 0
    curve: tuple[float, ...]  # the signal at each, strictly decreasing to a final 0
    at_40mm: tuple[tuple[str, tuple[int, ...]], ...]  # per light: each sensor's reading
    # (ExmoR's sensor order) of a white wall 40 mm ahead, head-on, without noise
    ambient_levels: tuple[tuple[str, float], ...]  # per light: the `O` reading
    ambient_offsets: tuple[float, ...]  # added per sensor: no two sensors read alike
    ambient_floor: float  # the brightest `O` reading
    relative_noise: float  # proximity: uniform multiplicative, +-this fraction
    noise_floor: int  # with noise, readings below this become random 0..floor-1

    def __post_init__(self) -> None:
        if len(self.ambient_offsets) != SENSOR_COUNT or any(
                len(row) != SENSOR_COUNT for _, row in self.at_40mm):
            raise ValueError(f"an IR response needs {SENSOR_COUNT} values per sensor row")
        if {light for light, _ in self.at_40mm} != {light for light, _ in self.ambient_levels}:
            raise ValueError("the 40 mm readings and the ambient levels must name the same "
                             "light conditions")


KHEPERA_I_IR = InfraredResponse(
    # Fits the facts sheet with Table 1's high 40 mm values (docs/twin.md says why).
    curve_mm=(0, 5, 10, 20, 30, 40, 50, 60, 70, 80),
    curve=(3.0, 1.9, 1.25, 1.15, 1.07, 1.0, 0.5, 0.13, 0.015, 0.0),
    at_40mm=tuple(TABLE_1.items()),
    ambient_levels=(("darkness", 500.0), ("daylight", 200.0)),
    ambient_offsets=(6, -4, 3, -7, 9, -2, 4, -5),
    ambient_floor=50.0,
    relative_noise=0.10,  # +-10 %, as in Michel's Khepera simulator
    noise_floor=7,
)
"""The Khepera I's sensors (the Khepera II's twin uses them too)."""

EPUCK_IR = InfraredResponse(
    # Webots' e-puck distance sensor table (from a calibrated robot), up to 70 mm; it
    # stops there at 67, and the twin's curve falls to 0 by 80 mm (a curve must end at 0).
    curve_mm=(0, 5, 10, 15, 20, 30, 40, 50, 60, 70, 80),
    curve=(4095, 2133.33, 1465.73, 601.46, 383.84, 234.93, 158.03, 120, 104.09, 67.19, 0),
    # One table for all eight sensors, and the same in both lights: the e-puck subtracts
    # the reading with its LED off from the one with it on, which cancels ambient light.
    at_40mm=(("darkness", (158,) * SENSOR_COUNT), ("daylight", (158,) * SENSOR_COUNT)),
    # 12 bits, high in the dark (Webots' light sensors read 4095 there); chosen, not measured.
    ambient_levels=(("darkness", 3900.0), ("daylight", 3000.0)),
    ambient_offsets=(24, -16, 12, -28, 36, -8, 16, -20),  # the Khepera's, on a 4x scale
    ambient_floor=200.0,
    relative_noise=0.06,  # sd 3.5 %, as Webots' table's 1.5-4.9 % over 15-70 mm
    noise_floor=28,  # the Khepera's 7 of 1023, on 4095
)
"""The e-puck's sensors (e-puck1 and e-puck2: the same IR sensors)."""
