"""Poses, the frames they are seen in, and the arc a two-wheeled body moves on.

Three frames meet in a run: the world (the twin's arena), the start frame (the odometry's
and the map's: x ahead of the start pose, y to its left) and the body (x ahead of the
robot, y to its left). A frame is given by its origin's pose in the frame around it, an
`(x, y, heading)` triple; `from_frame` and `into_frame` carry points across, numbers or
numpy arrays alike, and `pose_into_frame` a whole pose. Each is written once here, with its
floating-point operations in one fixed order (the seeded golden runs compare results bit
for bit, and an exploration is chaotic enough to amplify a changed last bit).

`arc_end` is the one integration of a differential drive's motion: with both wheels at
constant speeds the body moves on a circular arc, and its end follows exactly from the arc's
length and the turn. The twin moves its body with it, and the odometry its belief.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

SINC_SERIES_BELOW = 1e-6
"""Below this half-angle (rad) sin(x)/x is taken from its series 1 - x^2/6 (exact to double
there: the next term is below 1e-26)."""


@dataclass(frozen=True)
class Pose:
    """A pose in the start frame: where the odometry believes the robot is (or, on the
    twin, where it truly is, seen from its start)."""

    x: float = 0.0  # mm ahead of the start
    y: float = 0.0  # mm to the left of the start
    heading: float = 0.0  # rad, counter-clockwise from the start heading


def wrap_degrees(angle: float) -> float:
    """The same angle in (-180, 180]."""
    wrapped = math.remainder(angle, 360.0)  # exact, in [-180, 180]
    return 180.0 if wrapped == -180.0 else wrapped


def wrap_radians(angle: float) -> float:
    """The same angle in (-pi, pi]."""
    wrapped = math.remainder(angle, math.tau)
    return math.pi if wrapped == -math.pi else wrapped


def _trig(angle: Any) -> tuple[Any, Any]:
    if isinstance(angle, np.ndarray):
        return np.cos(angle), np.sin(angle)
    return math.cos(angle), math.sin(angle)


def rotate(xs: Any, ys: Any, angle: float) -> tuple[Any, Any]:
    """Vectors (numbers or arrays) turned counter-clockwise by `angle` (rad)."""
    c, s = math.cos(angle), math.sin(angle)
    return c * xs - s * ys, s * xs + c * ys


def from_frame(xs: Any, ys: Any, frame: Sequence[float]) -> tuple[Any, Any]:
    """Points given in a frame (numbers or arrays) in the frame around it, where the
    frame's origin has the pose `frame` = (x, y mm, heading rad)."""
    x0, y0, h0 = frame
    c, s = math.cos(h0), math.sin(h0)
    return x0 + c * xs - s * ys, y0 + s * xs + c * ys


def into_frame(xs: Any, ys: Any, frame: Sequence[float]) -> tuple[Any, Any]:
    """The inverse of `from_frame`: points of the outer frame seen from `frame`."""
    x0, y0, h0 = frame
    c, s = math.cos(h0), math.sin(h0)
    dx, dy = xs - x0, ys - y0
    return c * dx + s * dy, -s * dx + c * dy


def pose_into_frame(pose: Sequence[float], frame: Sequence[float]) -> Pose:
    """A pose (x, y, heading rad) of the outer frame seen from `frame`, e.g. the twin's
    true pose in the world seen from its start: x ahead, y left, heading in [-pi, pi]."""
    x, y = into_frame(pose[0], pose[1], frame)
    return Pose(x, y, math.remainder(pose[2] - frame[2], 2 * math.pi))


def sinc(x: Any) -> Any:
    """sin(x)/x, 1 at 0, for a number or an array."""
    if isinstance(x, np.ndarray):
        return np.where(np.abs(x) < SINC_SERIES_BELOW, 1.0 - x * x / 6.0,
                        np.sin(x) / np.where(x == 0, 1.0, x))
    return 1.0 - x * x / 6.0 if abs(x) < SINC_SERIES_BELOW else math.sin(x) / x


def arc_end(x: float, y: float, heading: float, distance: Any, turn: Any
            ) -> tuple[Any, Any, Any]:
    """Where a body at (x, y, heading rad) ends after an arc of signed length `distance`
    (mm, along the arc) that turns it by `turn` (rad, counter-clockwise); numbers, or
    arrays for many arcs from the same pose. The heading is not wrapped."""
    half = turn / 2.0
    if isinstance(half, float) and isinstance(distance, float):
        # The twin moves its body with this thousands of times a second: the scalar case
        # without the calls, the same operations as sinc and _trig.
        chord = distance * (1.0 - half * half / 6.0 if abs(half) < SINC_SERIES_BELOW
                            else math.sin(half) / half)
        angle = heading + half
        return x + chord * math.cos(angle), y + chord * math.sin(angle), heading + turn
    chord = distance * sinc(half)
    c, s = _trig(heading + half)
    return x + chord * c, y + chord * s, heading + turn


def arc_step(pose: Pose, left_mm: float, right_mm: float, wheel_base: float) -> Pose:
    """The pose after the wheels travelled `left_mm` and `right_mm` at constant speeds
    (the heading wrapped to (-pi, pi])."""
    turn = (right_mm - left_mm) / wheel_base  # rad, counter-clockwise
    x, y, heading = arc_end(pose.x, pose.y, pose.heading, (left_mm + right_mm) / 2.0, turn)
    return Pose(x, y, wrap_radians(heading))
