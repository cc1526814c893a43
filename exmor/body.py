"""The Khepera I's body: size, wheel base and where its eight IR sensors sit.

Shared by the twin (to simulate the sensors) and by the levels above (to place readings on
the map), so both agree on one geometry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

SENSOR_COUNT = 8

SENSOR_NAMES: tuple[str, ...] = (
    "left 90°", "left 45°", "left 10°", "right 10°",
    "right 45°", "right 90°", "right 170°", "left 170°",
)
"""The paper's names of sensors 0..7, in reply order."""

SENSOR_DIRECTIONS_DEG: tuple[float, ...] = (90, 45, 10, -10, -45, -90, -170, 170)
"""Where each sensor points, degrees from straight ahead, positive to the left."""

SENSOR_MOUNT_DEG: tuple[float, ...] = (68, 44, 13, -13, -44, -68, -158, 158)
"""Angle of each sensor's mount point on the body circle, positive to the left."""


@dataclass(frozen=True)
class SensorPose:
    """A sensor's position and pointing direction in the robot frame (x ahead, y left)."""

    x: float
    y: float
    direction: float  # radians, counter-clockwise from straight ahead


@dataclass(frozen=True)
class Body:
    """Geometry of one robot. The wheel base differs between models: a setting."""

    radius: float = 27.5  # mm, body diameter about 55 mm
    wheel_base: float = 53.0  # mm
    sensor_radius: float = 25.0  # mm, circle on which the sensors are mounted
    sensors: tuple[SensorPose, ...] = field(default=())

    @property
    def directions_deg(self) -> tuple[float, ...]:
        """Where each sensor points, degrees from straight ahead, positive to the left
        (rounded to 1e-9 degrees, so a Khepera I's are its whole numbers exactly)."""
        return tuple(round(math.degrees(s.direction), 9) for s in self.sensors)

    @property
    def sensor_names(self) -> tuple[str, ...]:
        """Each sensor named by where it looks, as the paper names the Khepera's ("left
        90°", "right 170°"): an e-puck's front sensors are "left 17°" and "right 17°"."""
        return tuple(f"{'left' if d > 0 else 'right'} {abs(round(d)):d}°"
                     for d in self.directions_deg)

    def __post_init__(self) -> None:
        if self.radius <= 0 or self.wheel_base <= 0 or self.sensor_radius < 0:
            raise ValueError("body radius, wheel base and sensor radius must be positive")
        if not self.sensors:
            poses = tuple(
                SensorPose(
                    self.sensor_radius * math.cos(math.radians(m)),
                    self.sensor_radius * math.sin(math.radians(m)),
                    math.radians(d),
                )
                for m, d in zip(SENSOR_MOUNT_DEG, SENSOR_DIRECTIONS_DEG)
            )
            object.__setattr__(self, "sensors", poses)
        if len(self.sensors) != SENSOR_COUNT:
            raise ValueError(f"a Khepera has {SENSOR_COUNT} sensors, got {len(self.sensors)}")


KHEPERA_I = Body()
