"""The flat shapes an arena is made of, and the checks a world file's shapes must pass.

Every obstacle is reduced to two primitives: closed polygons (boxes and thick walls become
polygons too) and circles; `scene.Scene` packs them for the fast queries.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence, Union

import numpy as np

_PAIR_BATCH = 1 << 18
"""Edge pairs `polygon_is_simple` tests at once (its memory bound)."""


@dataclass(frozen=True)
class Polygon:
    """A closed polygon, the last point joined back to the first."""

    points: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        if len(self.points) < 3:
            raise ValueError(f"a polygon needs at least 3 points, got {len(self.points)}")


@dataclass(frozen=True)
class Circle:
    """A solid disc."""

    x: float
    y: float
    r: float

    def __post_init__(self) -> None:
        if not self.r > 0:
            raise ValueError(f"a circle needs a positive radius, got {self.r}")


Shape = Union[Polygon, Circle]


def box_polygon(x: float, y: float, w: float, h: float) -> Polygon:
    """The axis-aligned box with lower-left corner (x, y), counter-clockwise."""
    return Polygon(((x, y), (x + w, y), (x + w, y + h), (x, y + h)))


def thick_segment(start: tuple[float, float], end: tuple[float, float],
                  thickness: float) -> Polygon:
    """The segment `start`-`end` grown by thickness/2 on every side, ends included.

    Growing the ends too (square caps) is what lets two walls that meet at a point join
    into a clean corner instead of leaving a notch on the outside.
    """
    (x0, y0), (x1, y1) = start, end
    length = math.hypot(x1 - x0, y1 - y0)
    if length == 0:
        raise ValueError("a thick segment needs two different end points")
    half = thickness / 2.0
    ux, uy = (x1 - x0) / length * half, (y1 - y0) / length * half  # along, half thickness
    nx, ny = -uy, ux  # to the left, half thickness
    return Polygon((
        (x0 - ux - nx, y0 - uy - ny), (x1 + ux - nx, y1 + uy - ny),
        (x1 + ux + nx, y1 + uy + ny), (x0 - ux + nx, y0 - uy + ny),
    ))


def polygon_area(points: Sequence[tuple[float, float]]) -> float:
    """Signed area (shoelace): positive when the points run counter-clockwise."""
    p = np.asarray(points, dtype=float)
    q = np.roll(p, -1, axis=0)
    return 0.5 * float(np.sum(p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]))


def polygon_is_simple(points: Sequence[tuple[float, float]]) -> bool:
    """Whether no two non-adjacent edges touch (a bow-tie would make 'inside' ambiguous).

    Two edges can touch only if their bounding boxes overlap, so the edges are sorted
    along one axis and only the pairs whose boxes overlap on it are tested (sweep and
    prune), in vectorised batches: O(n log n) plus the overlapping pairs, which for the
    polygons people draw is a few per edge. The test itself is exact (orientation signs),
    so the verdict does not depend on which pairs the pruning kept.
    """
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    n = len(p)
    if n < 4:
        return True  # every pair of a triangle's edges are neighbours
    a, b = p, np.roll(p, -1, axis=0)
    low, high = np.minimum(a, b), np.maximum(a, b)
    # Sweep along the axis on which fewer boxes overlap.
    plans = []
    for axis in (0, 1):
        order = np.argsort(low[:, axis], kind="stable")
        starts = low[order, axis]
        ends = np.searchsorted(starts, high[order, axis], side="right")
        counts = np.maximum(ends - np.arange(n) - 1, 0)
        plans.append((int(counts.sum()), axis, order, counts))
    _, axis, order, counts = min(plans, key=lambda plan: plan[0])
    other = 1 - axis
    done = np.cumsum(counts)
    k0 = 0
    while k0 < n:
        before = int(done[k0 - 1]) if k0 else 0
        k1 = max(k0 + 1, int(np.searchsorted(done, before + _PAIR_BATCH, side="right")))
        lens = counts[k0:k1]
        total = int(lens.sum())
        if total:
            first = np.repeat(np.arange(k0, k1), lens)
            second = first + 1 + np.arange(total) - np.repeat(np.cumsum(lens) - lens, lens)
            i, j = order[first], order[second]
            gap = np.abs(i - j)
            keep = ((gap != 1) & (gap != n - 1)  # neighbours share a corner by construction
                    & (low[i, other] <= high[j, other]) & (low[j, other] <= high[i, other]))
            i, j = i[keep], j[keep]
            if i.size and _segments_touch(a[i], b[i], a[j], b[j]).any():
                return False
        k0 = k1
    return True


def _segments_touch(p1: np.ndarray, p2: np.ndarray, q1: np.ndarray, q2: np.ndarray
                    ) -> np.ndarray:
    """Per row of the (k, 2) end-point arrays: whether segment p1-p2 touches q1-q2."""
    def orient(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
        (ax, ay), (bx, by), (cx, cy) = a.T, b.T, c.T
        return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)

    def on_segment(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
        low, high = np.minimum(a, b), np.maximum(a, b)
        return np.all((low <= c) & (c <= high), axis=1)

    d1, d2 = orient(q1, q2, p1), orient(q1, q2, p2)
    d3, d4 = orient(p1, p2, q1), orient(p1, p2, q2)
    crossing = (((d1 > 0) != (d2 > 0)) & ((d3 > 0) != (d4 > 0))
                & (d1 != 0) & (d2 != 0) & (d3 != 0) & (d4 != 0))
    return (crossing
            | ((d1 == 0) & on_segment(q1, q2, p1)) | ((d2 == 0) & on_segment(q1, q2, p2))
            | ((d3 == 0) & on_segment(p1, p2, q1)) | ((d4 == 0) & on_segment(p1, p2, q2)))
