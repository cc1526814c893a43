"""A `RayFan`: rays fixed to a moving body (the IR sensors' cones), cast with one matrix
product per pose.

`Scene.cast_rays` takes rays in world coordinates and tests each against every edge and
circle with some sixty small array operations. A body's rays are the same in its own frame
at every reading, and everything the hit tests need is linear in a few quantities of each
ray: its direction d, its origin o, cross(o, d), o . d and |o|^2. Moving the body maps those
quantities linearly, by a matrix whose entries are eight numbers of the pose (cos, sin, x,
y and four products), and each edge or circle turns them into the numbers its hit test
needs by a fixed linear combination. So, once per scene, the fan folds its rays, the eight
pose matrices and the scene's combinations into one table; a reading is then the eight
numbers times that table, and the hit tests on the result. Its answers equal
`Scene.cast_rays` up to rounding.
"""

from __future__ import annotations

import math

import numpy as np

from exmor.geometry.ray_hits import NO_HIT, RayHits
from exmor.geometry.scene import Scene

_PARALLEL = 1e-12
"""|cross(ray, edge)| below this counts as parallel, as in `Scene`."""

# Ray quantities, in this order: dx, dy, ox, oy, k = cross(o, d), 1, j = o . d, q = |o|^2.
# A pose (x, y, heading) maps the body-frame ones to the world-frame ones by the matrix
# sum(p[i] * _POSE_PARTS[i]), with p = (cos, sin, x cos + y sin, y cos - x sin, x, y,
# x^2 + y^2, 1); each part lists its (row, column, factor) entries.
_POSE_PARTS = (
    ((0, 0, 1), (1, 1, 1), (2, 2, 1), (3, 3, 1)),  # cos
    ((0, 1, 1), (2, 3, 1), (1, 0, -1), (3, 2, -1)),  # sin
    ((0, 6, 1), (1, 4, 1), (2, 7, 2)),  # x cos + y sin
    ((1, 6, 1), (3, 7, 2), (0, 4, -1)),  # y cos - x sin
    ((5, 2, 1),),  # x
    ((5, 3, 1),),  # y
    ((5, 7, 1),),  # x^2 + y^2
    ((4, 4, 1), (5, 5, 1), (6, 6, 1), (7, 7, 1)),  # 1
)


class RayFan:
    """Rays given in a body's frame: origins (ox, oy) and unit directions (dx, dy), 1-D.

    `weights` (optional) gives a number per shape index of the scenes it is cast in (e.g. a
    surface's reflectance); `cast_weighted` returns it times the incidence cosine per ray.
    """

    def __init__(self, ox: np.ndarray, oy: np.ndarray, dx: np.ndarray, dy: np.ndarray, *,
                 weights: np.ndarray | None = None) -> None:
        ox, oy, dx, dy = (np.asarray(a, dtype=float).ravel() for a in (ox, oy, dx, dy))
        if not ox.size == oy.size == dx.size == dy.size:
            raise ValueError("one origin and one direction per ray")
        self._rays = np.column_stack([dx, dy, ox, oy, ox * dy - oy * dx, np.ones(ox.size),
                                      ox * dx + oy * dy, ox * ox + oy * oy])
        self.size = ox.size
        self._weights = None if weights is None else np.asarray(weights, dtype=float)
        self._scene: Scene | None = None
        self._plan: _Plan | None = None

    def cast(self, scene: Scene, pose: tuple[float, float, float]) -> RayHits:
        """First hit of each ray with the body at `pose` (x, y, heading rad) in `scene`."""
        plan, flat = self._hits(scene, pose)
        if plan is None:
            return _nothing(self.size)
        best = plan.t.ravel()[flat]
        hit = best < np.inf
        column = flat // self.size
        index = np.where(hit, plan.owner[column], NO_HIT)
        cosine = np.where(hit, plan.incidence.ravel()[flat] / plan.size[column], 0.0)
        return RayHits(best, index, cosine)

    def cast_weighted(self, scene: Scene, pose: tuple[float, float, float]
                      ) -> tuple[np.ndarray, np.ndarray]:
        """Per ray: the distance to the first hit (inf if none), and the weight of the shape
        hit times the incidence cosine (any finite number where nothing was hit)."""
        plan, flat = self._hits(scene, pose)
        if plan is None:
            return np.full(self.size, np.inf), np.zeros(self.size)
        return (plan.t.ravel()[flat],
                plan.incidence.ravel()[flat] * plan.factor[flat // self.size])

    def _hits(self, scene: Scene, pose: tuple[float, float, float]
              ) -> tuple[_Plan | None, np.ndarray]:
        """The scene's plan with every edge's and circle's hit distance (inf for a miss)
        and incidence term filled in per ray, and per ray the flat index of its nearest."""
        if scene is not self._scene:
            self._scene, self._plan = scene, _plan(self, scene)
        plan = self._plan
        if plan is None:
            return None, np.empty(0, np.intp)
        x, y, heading = pose
        c, s = math.cos(heading), math.sin(heading)
        # One row per hit-test quantity (three per edge, two per circle), one column per ray.
        terms = (np.array((c, s, x * c + y * s, y * c - x * s, x, y, x * x + y * y, 1.0))
                 @ plan.table).reshape(-1, self.size)
        segments, circles, t, incidence = plan.segments, plan.circles, plan.t, plan.incidence
        if segments:
            denom = terms[:segments]  # cross(d, e)
            t_seg, u = t[:segments], plan.u
            with np.errstate(divide="ignore", invalid="ignore"):
                np.divide(terms[segments:2 * segments], denom, out=t_seg)
                np.divide(terms[2 * segments:3 * segments], denom, out=u)
            parallel = np.abs(denom, out=incidence[:segments]) < _PARALLEL  # |d x e|: / |e| = cos
            # nan (0 / 0) fails every comparison, so it is a miss too
            miss = ~((t_seg >= 0.0) & (u >= 0.0) & (u <= 1.0))
            miss |= parallel
            t_seg[miss] = np.inf
        if circles:
            at = 3 * segments
            b = terms[at:at + circles]  # (o - c) . d
            disc = b * b - terms[at + circles:]  # b^2 - (|o - c|^2 - r^2)
            root = np.sqrt(np.maximum(disc, 0.0), out=incidence[segments:])  # / r: the cosine
            far = root - b
            t_circ = t[segments:]
            np.subtract(-b, root, out=t_circ)  # the nearer crossing
            behind = t_circ < 0.0
            t_circ[behind] = far[behind]
            t_circ[~((disc >= 0.0) & (far >= 0.0))] = np.inf
        return plan, t.argmin(axis=0) * self.size + plan.ray


class _Plan:
    """What a fan needs of one scene: the folded table, buffers for the per-ray results,
    and per column its shape index, its size (edge length or radius) and weight / size."""

    def __init__(self, table: np.ndarray, segments: int, circles: int, rays: int,
                 owner: np.ndarray, size: np.ndarray, factor: np.ndarray) -> None:
        self.table, self.segments, self.circles = table, segments, circles
        # Per column (edge or circle) a row of per-ray results.
        self.t = np.empty((segments + circles, rays))
        self.incidence = np.empty((segments + circles, rays))
        self.u = np.empty((segments, rays))
        self.ray = np.arange(rays)
        self.owner, self.size, self.factor = owner, size, factor


def _plan(fan: RayFan, scene: Scene) -> _Plan | None:
    segments, circles = scene._seg_count, scene._circ_owner.size
    if not segments and not circles:
        return None
    blocks = []
    if segments:
        ax, ay, ex, ey = scene._ax[0], scene._ay[0], scene._ex[0], scene._ey[0]
        zero, one = np.zeros(segments), np.ones(segments)
        blocks += [
            np.stack([ey, -ex, zero, zero, zero, zero, zero, zero]),  # cross(d, e)
            np.stack([zero, zero, -ey, ex, zero, ax * ey - ay * ex, zero, zero]),  # cross(a - o, e)
            np.stack([-ay, ax, zero, zero, -one, zero, zero, zero]),  # cross(a - o, d)
        ]
    if circles:
        cx, cy, r = scene._cx[0], scene._cy[0], scene._cr[0]
        zero, one = np.zeros(circles), np.ones(circles)
        blocks += [
            np.stack([-cx, -cy, zero, zero, zero, zero, one, zero]),  # (o - c) . d
            np.stack([zero, zero, -2.0 * cx, -2.0 * cy, zero, cx * cx + cy * cy - r * r,
                      zero, one]),  # |o - c|^2 - r^2
        ]
    combinations = np.concatenate(blocks, axis=1)  # (8, 3 segments + 2 circles)
    parts = []
    for entries in _POSE_PARTS:
        pose_part = np.zeros((8, 8))
        for row, column, value in entries:
            pose_part[row, column] = value
        parts.append((fan._rays @ pose_part @ combinations).T.ravel())
    owner = np.concatenate([scene._seg_owner, scene._circ_owner]).astype(np.intp)
    size = np.concatenate([scene._seg_len, scene._cr[0]])
    weight = 1.0 if fan._weights is None else fan._weights[owner]
    return _Plan(np.stack(parts), segments, circles, fan.size, owner, size, weight / size)


def _nothing(rays: int) -> RayHits:
    return RayHits(np.full(rays, np.inf), np.full(rays, NO_HIT, dtype=np.intp), np.zeros(rays))
