"""IR calibration profiles: from a sensor's raw reading back to a distance (mm).

The paper measured every sensor at known distances under each light condition (its
Table 1 is the 40 mm column) because the curves differ by sensor and by light. A profile
keeps those measurements, one table per sensor, and inverts them each control tick:
linear between measured points on the raw axis, "nothing seen" (`math.inf`) at or below
the detection threshold or beyond the farthest point, the nearest measured distance when
a reading is brighter than any measured (saturation: a sensor cannot tell nearer).

A profile names the robot model it was measured on (`robot`, a Khepera I unless it says
otherwise) and the largest reading that robot gives (`max_raw`: 1023 on a Khepera, 4095
on an e-puck), so that a run never reads one robot's sensors through another's tables.

Profiles are small TOML files (docs/calibration.md), read by `profile_file`. This module
knows nothing of the twin; `exmor.calibration.twin` measures profiles on it.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass, field
from typing import Sequence

from exmor.body import SENSOR_COUNT, SENSOR_NAMES
from exmor.problems import FileProblems
from exmor.toml_text import toml_number, toml_string

MAX_RAW = 1023
"""Largest 10-bit reading: a Khepera's, the default."""

RAW_CEILING = 65535
"""No robot's reading goes beyond this (a table's readings are checked against the
profile's own `max_raw`)."""

DEFAULT_ROBOT = "khepera1"
"""The robot a profile was measured on when it does not say (files from before robots
had names were all measured on a Khepera I)."""

BUILTIN_LIGHTS: tuple[str, ...] = ("darkness", "daylight")
"""Light conditions with a profile shipped in exmor/data/calibration/."""


class CalibrationError(FileProblems):
    """A profile that cannot be used; `problems` holds every message (FILE:LINE:COL: ...)."""


@dataclass(frozen=True)
class SensorTable:
    """One sensor's mean raw readings at known distances, nearest first.

    The readings must not rise with distance (nearer reads brighter); equal neighbours
    (a saturated run at 1023, a flat floor) are allowed.
    """

    distances: tuple[float, ...]  # mm from the sensor's mount point, increasing
    raw: tuple[float, ...]  # mean reading at each distance, 0..1023, non-increasing

    def __post_init__(self) -> None:
        try:
            distances = tuple(float(d) for d in self.distances)
            raw = tuple(float(r) for r in self.raw)
        except (TypeError, ValueError):
            raise CalibrationError(["a sensor table holds numbers only"]) from None
        object.__setattr__(self, "distances", distances)
        object.__setattr__(self, "raw", raw)
        problem = _table_problem(distances, raw)
        if problem:
            raise CalibrationError([problem])


def _table_problem(distances: tuple[float, ...], raw: tuple[float, ...]) -> str | None:
    if len(distances) < 2 or len(distances) != len(raw):
        return (f"a sensor table needs at least 2 distances and one reading per distance, "
                f"got {len(distances)} distances and {len(raw)} readings")
    if not all(math.isfinite(d) and d > 0 for d in distances):
        return "distances must be positive numbers (mm)"
    if any(b <= a for a, b in zip(distances, distances[1:])):
        return "distances must increase"
    if not all(math.isfinite(r) and 0 <= r <= RAW_CEILING for r in raw):
        return f"readings must be numbers from 0 to {RAW_CEILING}"
    return rise_problem(distances, raw)


def rise_problem(distances: Sequence[float], raw: Sequence[float]) -> str | None:
    """Where a table's readings rise with distance, or None (a file reader says it too)."""
    for i in range(1, len(raw)):
        if raw[i] > raw[i - 1]:
            return (f"the readings must not rise with distance (nearer reads brighter): "
                    f"{toml_number(raw[i - 1])} at {toml_number(distances[i - 1])} mm, then "
                    f"{toml_number(raw[i])} at {toml_number(distances[i])} mm")
    return None


class _Inverse:
    """One sensor's table turned around for lookups: readings ascending, with slopes.

    Plain lists and `bisect` beat numpy for eight short lookups per tick. Runs of equal
    readings stay in; `bisect_right` then lands a reading equal to a run's value on the
    run's nearest point, which is the cautious answer (the obstacle may be that near).
    """

    __slots__ = ("raw", "distance", "slope", "lowest", "highest", "nearest")

    def __init__(self, table: SensorTable) -> None:
        raw = self.raw = list(reversed(table.raw))
        dist = self.distance = list(reversed(table.distances))
        self.slope = [0.0] + [(dist[i] - dist[i - 1]) / (raw[i] - raw[i - 1])
                              if raw[i] > raw[i - 1] else 0.0 for i in range(1, len(raw))]
        self.lowest, self.highest, self.nearest = raw[0], raw[-1], dist[-1]

    def lookup(self, raw: float, threshold: int, max_range: float) -> float:
        if raw <= threshold or raw < self.lowest:
            return math.inf
        if raw >= self.highest:
            return self.nearest
        i = bisect_right(self.raw, raw)
        d = self.distance[i - 1] + (raw - self.raw[i - 1]) * self.slope[i]
        return math.inf if d > max_range else d


@dataclass(frozen=True)
class CalibrationProfile:
    """Eight sensor tables measured under one light condition, and how to read them.

    `detection_threshold`: readings at or below it mean nothing is seen (the noise floor).
    `max_range` (mm): a distance beyond it is reported as nothing seen (`math.inf`).
    """

    name: str
    light: str
    sensors: tuple[SensorTable, ...]
    detection_threshold: int
    max_range: float
    measured: str = ""  # free text: when, how, by whom
    robot: str = DEFAULT_ROBOT  # the robot model measured (a profile name, exmor.khepera)
    max_raw: int = MAX_RAW  # that robot's largest reading
    _inverse: tuple[_Inverse, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "sensors", tuple(self.sensors))
        problems = self._problems()
        if problems:
            raise CalibrationError(problems)
        object.__setattr__(self, "max_range", float(self.max_range))
        object.__setattr__(self, "_inverse", tuple(_Inverse(t) for t in self.sensors))

    def _problems(self) -> list[str]:
        if len(self.sensors) != SENSOR_COUNT:
            return [f"a profile needs {SENSOR_COUNT} sensor tables, got {len(self.sensors)}"]
        problems = []
        if any(t.distances != self.sensors[0].distances for t in self.sensors):
            problems.append("every sensor table must use the same distances")
        top = self.max_raw
        if isinstance(top, bool) or not isinstance(top, int) or not 1 <= top <= RAW_CEILING:
            return [f"max_raw must be a whole number from 1 to {RAW_CEILING}"]
        if any(r > top for t in self.sensors for r in t.raw):
            problems.append(f"readings must be numbers from 0 to {top} (max_raw)")
        if not (isinstance(self.robot, str) and self.robot.strip()):
            problems.append("robot must name a robot model, such as \"khepera1\"")
        threshold = self.detection_threshold
        if isinstance(threshold, bool) or not isinstance(threshold, int) or not (
                0 <= threshold <= top):
            problems.append(f"detection_threshold must be a whole number from 0 to {top}")
        first, last = self.sensors[0].distances[0], self.sensors[0].distances[-1]
        if not (isinstance(self.max_range, (int, float)) and first <= self.max_range <= last):
            problems.append(f"max_range must be from {toml_number(first)} to {toml_number(last)} mm")
        return problems

    @property
    def distances_mm(self) -> tuple[float, ...]:
        """The distances every sensor was measured at, nearest first."""
        return self.sensors[0].distances

    def distance(self, sensor: int, raw: float) -> float:
        """Distance (mm) that `raw` on `sensor` means, or `math.inf` for nothing seen."""
        return self._inverse[sensor].lookup(raw, self.detection_threshold, self.max_range)

    def distances(self, raws: Sequence[float]) -> tuple[float, ...]:
        """`distance` for the eight readings of one `N` reply; called every control tick."""
        threshold, max_range = self.detection_threshold, self.max_range
        return tuple([inv.lookup(raw, threshold, max_range)
                      for inv, raw in zip(self._inverse, raws)])

    def seen_by(self, sensor: int) -> bool:
        """Whether any measured reading of `sensor` rose above the threshold.

        A weak sensor (the paper's sensor 4 reads 2 at 40 mm in darkness) never did: it
        reports nothing seen unless a reading exceeds the threshold, and then the nearest
        measured distance, since its table cannot tell more.
        """
        return self.sensors[sensor].raw[0] > self.detection_threshold

    def to_toml(self) -> str:
        """The profile in the file format `parse_profile` reads."""
        lines = [
            "# ExmoR IR calibration profile (docs/calibration.md): the mean raw reading of",
            f"# each sensor, 0..{self.max_raw}, with a white wall at each distance, the "
            "sensor's axis",
            "# perpendicular to it; distances in mm from the sensor's mount point.",
            f"name = {toml_string(self.name)}",
            f"light = {toml_string(self.light)}",
        ]
        if (self.robot, self.max_raw) != (DEFAULT_ROBOT, MAX_RAW):
            lines += [f"robot = {toml_string(self.robot)}", f"max_raw = {self.max_raw}"]
        if self.measured:
            lines.append(f"measured = {toml_string(self.measured)}")
        lines += [
            f"detection_threshold = {self.detection_threshold}"
            "  # readings at or below it: nothing seen",
            f"max_range = {toml_number(self.max_range)}  # mm; farther means nothing seen",
            f"distances = [{', '.join(toml_number(d) for d in self.distances_mm)}]",
        ]
        for index, table in enumerate(self.sensors):
            lines += ["", f"[sensor.{index}]  # {SENSOR_NAMES[index]}",
                      f"raw = [{', '.join(toml_number(r) for r in table.raw)}]"]
        return "\n".join(lines) + "\n"
