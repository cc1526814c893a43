"""What a map is built from: the sensor model's settings and one range reading.

The three grid methods were written for wide sonar beams with metres of range; on the
Khepera the "beam" is an IR cone of a few centimetres, so the cone width, the range error
and the range limits are settings here, not constants of the methods.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import NamedTuple, Protocol, Sequence

import numpy as np

from exmor.body import KHEPERA_I, SENSOR_COUNT, Body


@dataclass(frozen=True)
class SensorModel:
    """The cone every reading is spread over (mm and degrees, as a person states them)."""

    cone_width_deg: float = 30.0  # full opening angle of the cone
    range_error: float = 5.0  # mm, half the thickness of the arc where the reflector is
    max_range: float = 60.0  # mm, farther readings count as "nothing seen"
    min_range: float = 0.0  # mm, no evidence nearer than this

    def __post_init__(self) -> None:
        for name in ("cone_width_deg", "range_error", "max_range", "min_range"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real) \
                    or not math.isfinite(value):
                raise ValueError(f"the sensor model's {name} must be a finite number, "
                                 f"got {value!r}")
        if not 0.0 < self.cone_width_deg < 180.0:
            raise ValueError("the cone width must be between 0 and 180 degrees, "
                             f"got {self.cone_width_deg}")
        if not self.range_error > 0.0:
            raise ValueError(f"the range error must be > 0 mm, got {self.range_error}")
        if self.min_range < 0.0:
            raise ValueError(f"the minimum range must be >= 0 mm, got {self.min_range}")
        if not self.max_range > self.min_range:
            raise ValueError(f"the maximum range ({self.max_range} mm) must exceed the "
                             f"minimum range ({self.min_range} mm)")

    @property
    def cone_width(self) -> float:
        """The opening angle in radians (the methods compute in radians only)."""
        return math.radians(self.cone_width_deg)

    @property
    def reach(self) -> float:
        """Farthest distance a reading can change: the arc of a hit at max_range."""
        return self.max_range + self.range_error


class Reading(NamedTuple):
    """One range reading in the map frame (= the odometry start frame).

    A NamedTuple, not a dataclass: eight of these are made every tick, and a tuple is
    the cheapest record Python has (and unpacks into four floats in one step).
    """

    x: float  # mm, sensor position
    y: float  # mm
    direction: float  # rad, counter-clockwise, where the sensor points
    distance: float  # mm; math.inf (or beyond max_range) = nothing seen

    def end(self) -> tuple[float, float]:
        """Where the sensor sees something: `distance` mm along its direction."""
        return (self.x + self.distance * math.cos(self.direction),
                self.y + self.distance * math.sin(self.direction))


class _PoseLike(Protocol):
    x: float
    y: float
    heading: float


class PerceptLike(Protocol):
    """The part of `exmor.behaviours.percept.Percept` a map needs.

    Written out here because the import rules place the maps below the behaviours: the
    maps may not import them, and a structural type needs no import.
    """

    @property
    def pose(self) -> _PoseLike: ...

    @property
    def distances(self) -> Sequence[float]: ...


ALL_SENSORS: tuple[int, ...] = tuple(range(SENSOR_COUNT))


def check_sensors(sensors: Sequence[int]) -> tuple[int, ...]:
    """The sensor indices as a tuple, refused if out of range or repeated."""
    chosen = tuple(sensors)
    for index in chosen:
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) \
                or not 0 <= index < SENSOR_COUNT:
            raise ValueError(f"sensors are numbered 0..{SENSOR_COUNT - 1}, got {index!r}")
    if len(set(chosen)) != len(chosen):
        raise ValueError(f"each sensor may be chosen once, got {list(chosen)}")
    return tuple(int(i) for i in chosen)


def readings_from_percept(percept: PerceptLike, body: Body = KHEPERA_I,
                          sensors: Sequence[int] = ALL_SENSORS) -> list[Reading]:
    """The chosen sensors' readings, placed by composing the odometry pose with each
    sensor's mount pose on the body (as `exmor.geometry.from_frame` does, the turn's
    cosine and sine taken once for all of them: this runs every tick)."""
    pose = percept.pose
    x0, y0, heading = pose.x, pose.y, pose.heading
    c, s = math.cos(heading), math.sin(heading)
    mounts, distances = body.sensors, percept.distances
    readings = []
    for index in sensors:
        mount = mounts[index]
        readings.append(Reading(x0 + c * mount.x - s * mount.y, y0 + s * mount.x + c * mount.y,
                                heading + mount.direction, float(distances[index])))
    return readings
