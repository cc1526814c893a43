"""The goal level's last approach: a goal beside a wall is reached in spite of the avoid level.

Subsumption puts the avoid level over every other (safety first). Near a goal that lies
closer to a wall than the avoid rules' reach (about 60 mm), that order fights the exercise:
the goal rules drive towards the goal, the avoid rules see the wall beyond it and turn
away, and the robot circles a few centimetres from where it should stop. The wall is not in
the way, though: it lies *beyond* the goal. So within `LAST_APPROACH_MM` of the goal, when
every point the IR sensors see lies clear of the straight way to the goal by the body's
radius and a margin, the goal level's proposal suppresses the avoid level for that tick.
Anything seen on that way, or near it, gives the avoid level back at once.

It comes with the goal level's escape and is switched off with it (`goal.escape = false`,
`exmor run --no-escape`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from exmor.body import KHEPERA_I, Body

LAST_APPROACH_MM = 90.0
"""Within this distance of the goal the robot may pass the avoid level: a wall that close
beyond the goal is one the avoid rules would already turn away from."""

MARGIN_MM = 5.0
"""Clearance beyond the body's radius that the way to the goal must keep from every point
the sensors see."""


def _segment_distance(px: float, py: float, gx: float, gy: float) -> float:
    """Distance of point p from the segment from the robot's centre (0, 0) to g."""
    length2 = gx * gx + gy * gy
    t = 0.0 if length2 == 0.0 else max(0.0, min(1.0, (px * gx + py * gy) / length2))
    return math.hypot(px - t * gx, py - t * gy)


def way_is_clear(distances: Sequence[float], rho: float, alpha: float,
                 body: Body = KHEPERA_I, margin: float = MARGIN_MM) -> bool:
    """Whether the straight way to a goal `rho` mm away at bearing `alpha` (degrees,
    positive to the right) keeps the body clear of everything the sensors see.

    Each finite reading is placed where the sensor looks (robot frame: x ahead, y left);
    a reading stands for a surface somewhere in the sensor's cone, and the margin covers
    that only near the robot, which is where the last approach happens.
    """
    bearing = math.radians(-alpha)
    gx, gy = rho * math.cos(bearing), rho * math.sin(bearing)
    clear = body.radius + margin
    for sensor, distance in zip(body.sensors, distances):
        if not math.isfinite(distance):
            continue
        px = sensor.x + distance * math.cos(sensor.direction)
        py = sensor.y + distance * math.sin(sensor.direction)
        if _segment_distance(px, py, gx, gy) < clear:
            return False
    return True


def passes_avoid(distances: Sequence[float], rho: float, alpha: float,
                 body: Body = KHEPERA_I) -> bool:
    """Whether the goal level's proposal may suppress the avoid level this tick."""
    return rho < LAST_APPROACH_MM and way_is_clear(distances, rho, alpha, body)
