"""Flat shapes and the vectorised queries the twin and the map scoring share.

Every obstacle is reduced to two primitives: closed polygons (boxes and thick walls become
polygons too) and circles. A `Scene` packs them, plus an optional walled arena rectangle,
into numpy arrays once, so that the hot queries (many rays against every edge and circle at
once, the clearance around the robot's body) are a handful of array operations, not Python
loops. Leaf module: stdlib and numpy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence, Union

import numpy as np

NO_HIT = -1
"""Index reported for a ray that hit nothing."""

_PARALLEL = 1e-12
"""|cross(ray, edge)| below this counts as parallel (edges are mm long, rays unit)."""

_POINT_CHUNK_CELLS = 1 << 20
"""Largest points x edges matrix built at once by `occupied` (memory bound for big grids)."""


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
    """Whether no two non-adjacent edges touch (a bow-tie would make 'inside' ambiguous)."""
    p = np.asarray(points, dtype=float)
    n = len(p)
    a, b = p, np.roll(p, -1, axis=0)
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue  # neighbours share a corner by construction
            if _segments_touch(a[i], b[i], a[j], b[j]):
                return False
    return True


def _segments_touch(p1: np.ndarray, p2: np.ndarray, q1: np.ndarray, q2: np.ndarray) -> bool:
    def orient(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
        return float((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

    def on_segment(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> bool:
        return (min(a[0], b[0]) <= c[0] <= max(a[0], b[0])
                and min(a[1], b[1]) <= c[1] <= max(a[1], b[1]))

    d1, d2 = orient(q1, q2, p1), orient(q1, q2, p2)
    d3, d4 = orient(p1, p2, q1), orient(p1, p2, q2)
    if ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0)) and 0 not in (d1, d2, d3, d4):
        return True
    return ((d1 == 0 and on_segment(q1, q2, p1)) or (d2 == 0 and on_segment(q1, q2, p2))
            or (d3 == 0 and on_segment(p1, p2, q1)) or (d4 == 0 and on_segment(p1, p2, q2)))


@dataclass(frozen=True)
class RayHits:
    """Per ray: distance to the first surface (inf if none), which shape, incidence cosine.

    `index` is the shape's position in the scene (the arena walls are `Scene.arena_index`),
    `NO_HIT` if nothing was hit; `cosine` is |cos| of the angle between the ray and the
    surface normal (1 = head-on, 0 = grazing; 0 where nothing was hit).
    """

    distance: np.ndarray
    index: np.ndarray
    cosine: np.ndarray


class Scene:
    """Shapes packed into arrays once, for fast repeated queries.

    `arena=(width, height)` adds the walled rectangle [0, width] x [0, height]: its four
    walls stop rays, and everything outside it counts as solid.
    """

    def __init__(self, shapes: Sequence[Shape], arena: tuple[float, float] | None = None, *,
                 ids: Sequence[int] | None = None, arena_index: int | None = None) -> None:
        self.shapes: tuple[Shape, ...] = tuple(shapes)
        self.arena = None if arena is None else (float(arena[0]), float(arena[1]))
        # `ids` lets a part of a scene (see `near`) report the indices of the whole.
        self.ids: tuple[int, ...] = tuple(range(len(self.shapes))) if ids is None else tuple(ids)
        if len(self.ids) != len(self.shapes):
            raise ValueError("one id per shape")
        self.arena_index = len(self.shapes) if arena_index is None else arena_index
        polygons = [(i, s) for i, s in zip(self.ids, self.shapes) if isinstance(s, Polygon)]
        circles = [(i, s) for i, s in zip(self.ids, self.shapes) if isinstance(s, Circle)]

        starts, ends, owners = [], [], []
        for i, poly in polygons:
            pts = np.asarray(poly.points, dtype=float)
            starts.append(pts)
            ends.append(np.roll(pts, -1, axis=0))
            owners.append(np.full(len(pts), i))
        self._poly_edge_count = sum(len(s) for s in starts)
        if self.arena is not None:
            w, h = self.arena
            corners = np.array([[0, 0], [w, 0], [w, h], [0, h]], dtype=float)
            starts.append(corners)
            ends.append(np.roll(corners, -1, axis=0))
            owners.append(np.full(4, self.arena_index))
        a = np.concatenate(starts) if starts else np.zeros((0, 2))
        b = np.concatenate(ends) if ends else np.zeros((0, 2))
        self._seg_owner = np.concatenate(owners).astype(np.intp) if owners else np.zeros(0, np.intp)
        e = b - a
        # Row vectors, shaped (1, S), so that they broadcast against column vectors of rays.
        self._ax, self._ay = a[None, :, 0].copy(), a[None, :, 1].copy()
        self._ex, self._ey = e[None, :, 0].copy(), e[None, :, 1].copy()
        length = np.hypot(e[:, 0], e[:, 1])
        # A zero-length edge can never be hit; 1.0 only keeps the divisions quiet.
        self._seg_len = np.where(length > 0, length, 1.0)
        self._seg_len2 = (self._seg_len**2)[None, :]
        self._seg_count = len(a)
        # x offset per unit of y along each edge, for the crossing-number inside test.
        ey = e[:, 1]
        self._slope = np.where(ey != 0, e[:, 0] / np.where(ey != 0, ey, 1.0), 0.0)[None, :]
        self._by = b[None, :, 1].copy()
        poly_ids = [i for i, _ in polygons]
        self._poly_ids = np.asarray(poly_ids, dtype=np.intp)
        onehot = np.zeros((self._poly_edge_count, len(poly_ids)))
        for column, (i, poly) in enumerate(polygons):
            onehot[self._seg_owner[: self._poly_edge_count] == i, column] = 1.0
        self._edge_to_polygon = onehot

        self._circ_owner = np.asarray([i for i, _ in circles], dtype=np.intp)
        self._cx = np.asarray([[c.x for _, c in circles]], dtype=float).reshape(1, -1)
        self._cy = np.asarray([[c.y for _, c in circles]], dtype=float).reshape(1, -1)
        self._cr = np.asarray([[c.r for _, c in circles]], dtype=float).reshape(1, -1)
        self._cr2 = self._cr**2

    def near(self, x: float, y: float, reach: float) -> Scene:
        """The part of this scene that matters within `reach` of (x, y), same indices.

        Keeps every shape whose outline comes within `reach` of the point or that contains
        it, and the arena. For a point p at distance e from (x, y), every query about
        distances below reach - e then answers exactly as the whole scene would.
        """
        keep: set[int] = set()
        if self._poly_edge_count:
            m = self._poly_edge_count
            wx, wy = x - self._ax[0, :m], y - self._ay[0, :m]
            ex, ey = self._ex[0, :m], self._ey[0, :m]
            u = np.clip((wx * ex + wy * ey) / self._seg_len2[0, :m], 0.0, 1.0)
            d = np.hypot(wx - u * ex, wy - u * ey)
            keep.update(int(i) for i in np.unique(self._seg_owner[:m][d <= reach]))
            inside = self._inside_polygon_index(np.array([[x]]), np.array([[y]]))
            if inside is not None and inside[0] >= 0:
                keep.add(int(inside[0]))
        if self._circ_owner.size:
            d = np.hypot(x - self._cx[0], y - self._cy[0]) - self._cr[0]
            keep.update(int(i) for i in self._circ_owner[d <= reach])
        position = {shape_id: k for k, shape_id in enumerate(self.ids)}
        chosen = sorted(keep)
        return Scene([self.shapes[position[i]] for i in chosen], self.arena, ids=chosen,
                     arena_index=self.arena_index)

    # --- rays -------------------------------------------------------------------------

    def cast_rays(self, origins: np.ndarray, directions: np.ndarray) -> RayHits:
        """First hit of each ray `origins[k] + t * directions[k]`, t >= 0.

        `origins` and `directions` are (R, 2) arrays; directions must be unit vectors for
        the distances to be in the scene's units. A ray that starts inside a shape reports
        where it leaves it.
        """
        origins = np.asarray(origins, dtype=float)
        directions = np.asarray(directions, dtype=float)
        return self.cast_rays_xy(origins[:, 0:1], origins[:, 1:2],
                                 directions[:, 0:1], directions[:, 1:2])

    def cast_rays_xy(self, ox: np.ndarray, oy: np.ndarray,
                     dx: np.ndarray, dy: np.ndarray) -> RayHits:
        """`cast_rays` on (R, 1) column arrays: the form the IR model already has at hand."""
        rays = ox.shape[0]
        best = np.full(rays, np.inf)
        index = np.full(rays, NO_HIT, dtype=np.intp)
        cosine = np.zeros(rays)
        rows = np.arange(rays)
        if self._seg_count:
            denom = dx * self._ey - dy * self._ex  # cross(d, e), (R, S)
            wx = self._ax - ox
            wy = self._ay - oy
            # Parallel (or so nearly that t would overflow): never a hit.
            denom_or_nan = np.where(np.abs(denom) < _PARALLEL, np.nan, denom)
            t = (wx * self._ey - wy * self._ex) / denom_or_nan
            u = (wx * dy - wy * dx) / denom_or_nan
            t = np.where((t >= 0.0) & (u >= 0.0) & (u <= 1.0), t, np.inf)
            k = np.argmin(t, axis=1)
            best = t[rows, k]
            hit = np.isfinite(best)
            index = np.where(hit, self._seg_owner[k], NO_HIT)
            # |cross(d, e)| / |e| is the cosine between the ray and the edge's normal.
            cosine = np.where(hit, np.abs(denom[rows, k]) / self._seg_len[k], 0.0)
        if self._circ_owner.size:
            fx = ox - self._cx
            fy = oy - self._cy
            b = fx * dx + fy * dy
            disc = b * b - (fx * fx + fy * fy - self._cr2)
            root = np.sqrt(np.maximum(disc, 0.0))
            near = -b - root
            t = np.where(near >= 0.0, near, -b + root)
            t = np.where((disc >= 0.0) & (t >= 0.0), t, np.inf)
            k = np.argmin(t, axis=1)
            tc = t[rows, k]
            closer = tc < best
            best = np.where(closer, tc, best)
            index = np.where(closer, self._circ_owner[k], index)
            # For both roots |d . n| = sqrt(disc) / r.
            cosine = np.where(closer, root[rows, k] / self._cr[0, k], cosine)
        return RayHits(best, index, cosine)

    # --- points -----------------------------------------------------------------------

    def clearance(self, xs: np.ndarray | float, ys: np.ndarray | float
                  ) -> tuple[np.ndarray, np.ndarray]:
        """Distance from each point to the nearest solid, and that solid's index.

        Zero inside a shape or outside the arena; NO_HIT (with distance inf) only for an
        empty scene.
        """
        px = np.atleast_1d(np.asarray(xs, dtype=float)).reshape(-1, 1)
        py = np.atleast_1d(np.asarray(ys, dtype=float)).reshape(-1, 1)
        n = px.shape[0]
        dist = np.full(n, np.inf)
        index = np.full(n, NO_HIT, dtype=np.intp)
        if self._seg_count:
            wx, wy = px - self._ax, py - self._ay
            u = np.clip((wx * self._ex + wy * self._ey) / self._seg_len2, 0.0, 1.0)
            d = np.hypot(wx - u * self._ex, wy - u * self._ey)
            k = np.argmin(d, axis=1)
            dist = d[np.arange(n), k]
            index = self._seg_owner[k]
        if self._circ_owner.size:
            d = np.hypot(px - self._cx, py - self._cy) - self._cr
            k = np.argmin(d, axis=1)
            dc = d[np.arange(n), k]
            inside_circle = dc < 0.0
            closer = np.abs(dc) < dist
            index = np.where(closer | inside_circle, self._circ_owner[k], index)
            dist = np.where(inside_circle, 0.0, np.where(closer, np.abs(dc), dist))
        inside = self._inside_polygon_index(px, py)
        if inside is not None:
            index = np.where(inside >= 0, inside, index)
            dist = np.where(inside >= 0, 0.0, dist)
        if self.arena is not None:
            w, h = self.arena
            outside = (px[:, 0] < 0) | (px[:, 0] > w) | (py[:, 0] < 0) | (py[:, 0] > h)
            index = np.where(outside, self.arena_index, index)
            dist = np.where(outside, 0.0, dist)
        return dist, index

    def outline_distance(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """Distance from each point to the nearest edge or circle rim (negative inside a circle).

        Cheaper than `clearance` (no inside tests) and equal to it for points outside every
        shape: enough for a body that moves in steps shorter than its radius from a free
        position, since it cannot get inside a shape without coming near its outline.
        """
        px = np.asarray(xs, dtype=float).reshape(-1, 1)
        py = np.asarray(ys, dtype=float).reshape(-1, 1)
        dist = np.full(px.shape[0], np.inf)
        if self._seg_count:
            wx, wy = px - self._ax, py - self._ay
            u = np.clip((wx * self._ex + wy * self._ey) / self._seg_len2, 0.0, 1.0)
            gx, gy = wx - u * self._ex, wy - u * self._ey
            dist = np.sqrt(np.min(gx * gx + gy * gy, axis=1))
        if self._circ_owner.size:
            rim = np.hypot(px - self._cx, py - self._cy) - self._cr
            dist = np.minimum(dist, np.min(rim, axis=1))
        return dist

    def circle_overlaps(self, x: float, y: float, r: float) -> bool:
        """Whether a disc of radius r at (x, y) overlaps a shape or reaches out of the arena.

        Touching (clearance exactly r) is not an overlap.
        """
        dist, _ = self.clearance(x, y)
        return bool(dist[0] < r)

    def occupied(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """Boolean array, shaped like xs: which points lie in a shape or outside the arena.

        Points exactly on an edge may fall either way; rasterise at cell centres.
        """
        xs = np.asarray(xs, dtype=float)
        ys = np.asarray(ys, dtype=float)
        shape = np.broadcast_shapes(xs.shape, ys.shape)
        px = np.broadcast_to(xs, shape).reshape(-1)
        py = np.broadcast_to(ys, shape).reshape(-1)
        result = np.zeros(px.shape[0], dtype=bool)
        width = max(self._poly_edge_count, self._circ_owner.size, 1)
        step = max(1, _POINT_CHUNK_CELLS // width)
        for lo in range(0, px.shape[0], step):
            cx, cy = px[lo:lo + step, None], py[lo:lo + step, None]
            hit = np.zeros(cx.shape[0], dtype=bool)
            inside = self._inside_polygon_index(cx, cy)
            if inside is not None:
                hit |= inside >= 0
            if self._circ_owner.size:
                hit |= np.any((cx - self._cx) ** 2 + (cy - self._cy) ** 2 < self._cr2, axis=1)
            if self.arena is not None:
                w, h = self.arena
                hit |= (cx[:, 0] < 0) | (cx[:, 0] > w) | (cy[:, 0] < 0) | (cy[:, 0] > h)
            result[lo:lo + step] = hit
        return result.reshape(shape)

    def _inside_polygon_index(self, px: np.ndarray, py: np.ndarray) -> np.ndarray | None:
        """Per (P, 1) point: index of a polygon containing it, or -1 (crossing number)."""
        m = self._poly_edge_count
        if m == 0:
            return None
        ay, by = self._ay[:, :m], self._by[:, :m]
        straddles = (ay > py) != (by > py)
        x_cross = self._ax[:, :m] + (py - ay) * self._slope[:, :m]
        crossings = (straddles & (px < x_cross)).astype(float)
        odd = (crossings @ self._edge_to_polygon).astype(np.int64) % 2 == 1
        first = np.argmax(odd, axis=1)
        return np.where(odd[np.arange(px.shape[0]), first], self._poly_ids[first], -1)


class LocalView:
    """The part of a scene around a moving point, rebuilt only after it moved `slack`.

    A robot asks the same questions about the same few nearby shapes thousands of times;
    answering them against those shapes alone keeps the arrays small. The scene that
    `around(x, y)` returns answers exactly, for a point p at distance e from (x, y), every
    question about distances below `trusted` - e, where `trusted` = reach - slack.
    """

    def __init__(self, scene: Scene, reach: float, slack: float) -> None:
        if not 0 < slack < reach:
            raise ValueError("need 0 < slack < reach")
        self.scene = scene
        self.reach = float(reach)
        self.slack = float(slack)
        self.trusted = self.reach - self.slack
        self._centre: tuple[float, float] | None = None
        self._local: Scene = scene

    def around(self, x: float, y: float) -> Scene:
        c = self._centre
        if c is None or (x - c[0]) ** 2 + (y - c[1]) ** 2 > self.slack**2:
            self._local = self.scene.near(x, y, self.reach)
            self._centre = (x, y)
        return self._local
