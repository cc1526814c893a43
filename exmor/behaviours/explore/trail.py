"""The way the robot came: its own path (odometry) as a graph it can find a route back along.

Where the sector planner has only guesses left (the robot stands among wall sectors, and a
straight drive out of them has failed before), the places the robot has been are the one
thing known to be passable: a route along its own path gets round a thin wall's tip that a
straight drive or a step across the wall's sectors pushes into (room 81043: 600 s spent at
a black wall, 46 targets given up).
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable

Point = tuple[float, float]

SPACING_MM = 10.0
"""A point is kept once the robot is this far from the last one kept."""

JOIN_MM = 15.0
"""Two points of the path this near are one place: the route may go from one to the other
(where the path crossed or ran beside itself)."""

BREAK_MM = 40.0
"""Successive points farther apart than this are not joined: the odometry was corrected in
between (a recovery's pose correction), and nothing says the robot went the straight way.
The exploration notes no point during a recovery's moves either, so most recoveries break
the path too (noting them was tried: of 720 runs of the Khepera I and the e-puck it
changed 42, the mean times by up to +1.3 s, the good runs not at all)."""

ROUTE_STEP_MM = 30.0
"""A route's points are thinned to about this spacing: the goal level drives point to point."""


class Trail:
    """The robot's path, point by point, with a spatial index for the joins."""

    def __init__(self, spacing: float = SPACING_MM, join: float = JOIN_MM) -> None:
        self.spacing = spacing
        self.join = join
        self.points: list[Point] = []
        self._cells: dict[tuple[int, int], list[int]] = {}

    def __len__(self) -> int:
        return len(self.points)

    def add(self, x: float, y: float) -> None:
        """Note where the robot is (kept when it has moved `spacing` mm since the last)."""
        if not (math.isfinite(x) and math.isfinite(y)):
            return
        if self.points:
            lx, ly = self.points[-1]
            if math.hypot(x - lx, y - ly) < self.spacing:
                return
        self._cells.setdefault(self._cell(x, y), []).append(len(self.points))
        self.points.append((x, y))

    def _cell(self, x: float, y: float) -> tuple[int, int]:
        return math.floor(x / self.join), math.floor(y / self.join)

    def _near(self, k: int) -> list[int]:
        """Points within `join` mm of point k (itself excluded)."""
        x, y = self.points[k]
        ci, cj = self._cell(x, y)
        out = []
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                for m in self._cells.get((ci + di, cj + dj), ()):
                    if m != k and math.dist(self.points[m], (x, y)) <= self.join:
                        out.append(m)
        return out

    def route(self, arrive: Callable[[Point], bool]) -> list[Point] | None:
        """The shortest way along the path from its end (where the robot is) to the nearest
        point `arrive` says yes to, thinned to about `ROUTE_STEP_MM` (its last point kept).
        None when no point it can reach will do."""
        if not self.points:
            return None
        points = self.points
        first = len(points) - 1
        best = {first: 0.0}
        came: dict[int, int | None] = {first: None}
        queue = [(0.0, first)]
        end = None
        while queue:
            cost, k = heapq.heappop(queue)
            if cost > best[k]:
                continue
            if arrive(points[k]):
                end = k
                break
            steps = [m for m in (k - 1, k + 1) if 0 <= m < len(points)
                     and math.dist(points[m], points[k]) <= BREAK_MM]
            for m in steps + self._near(k):
                c = cost + math.dist(points[m], points[k])
                if c < best.get(m, math.inf):
                    best[m] = c
                    came[m] = k
                    heapq.heappush(queue, (c, m))
        if end is None:
            return None
        chain = [end]
        while (k := came[chain[-1]]) is not None:
            chain.append(k)
        chain.reverse()
        return _thin([points[k] for k in chain])


def _thin(points: list[Point]) -> list[Point]:
    """Every point about `ROUTE_STEP_MM` along the polyline, and the last one."""
    out = [points[0]]
    travelled = 0.0
    for a, b in zip(points, points[1:]):
        travelled += math.dist(a, b)
        if travelled >= ROUTE_STEP_MM:
            out.append(b)
            travelled = 0.0
    if out[-1] != points[-1]:
        out.append(points[-1])
    return out[1:] or out
