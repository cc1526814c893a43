"""Readings computed by geometry (no twin): a sensor cone against straight walls."""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from exmor.behaviours.command import MotionCommand
from exmor.behaviours.percept import Percept, Pose
from exmor.body import KHEPERA_I
from exmor.maps import Reading, SensorModel

RAYS_PER_CONE = 301


def cone_distance_to_wall(x: float, y: float, direction: float, wall_y: float,
                          x_span: tuple[float, float], model: SensorModel) -> float:
    """What an ideal cone sensor at (x, y) reads of the horizontal wall face y = wall_y
    (seen from below, between x_span): the nearest hit over the cone; inf beyond range."""
    half = model.cone_width / 2
    angles = direction + np.linspace(-half, half, RAYS_PER_CONE)
    sin_a = np.sin(angles)
    upward = sin_a > 1e-9
    t = np.where(upward, (wall_y - y) / np.where(upward, sin_a, 1.0), np.inf)
    hit_x = x + np.where(np.isfinite(t), t, 0.0) * np.cos(angles)
    t = np.where((t >= 0) & (hit_x >= x_span[0]) & (hit_x <= x_span[1]), t, np.inf)
    nearest = float(t.min())
    return nearest if nearest <= model.max_range else math.inf


def percept_at(x: float, y: float, heading: float,
               distances: Sequence[float]) -> Percept:
    return Percept(0.0, (0,) * 8, (0,) * 8, tuple(distances), Pose(x, y, heading),
                   MotionCommand(0.0, 0.0))


def wall_percept(x: float, y: float, heading: float, wall_y: float,
                 x_span: tuple[float, float], model: SensorModel) -> Percept:
    """The robot at (x, y, heading) in front of one wall: all eight distances exact."""
    cos_h, sin_h = math.cos(heading), math.sin(heading)
    distances = []
    for mount in KHEPERA_I.sensors:
        sx = x + mount.x * cos_h - mount.y * sin_h
        sy = y + mount.x * sin_h + mount.y * cos_h
        distances.append(cone_distance_to_wall(sx, sy, heading + mount.direction, wall_y,
                                               x_span, model))
    return percept_at(x, y, heading, distances)


def reading_towards(x: float, y: float, direction_deg: float, distance: float) -> Reading:
    return Reading(x, y, math.radians(direction_deg), distance)
