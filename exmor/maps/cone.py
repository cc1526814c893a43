"""Which cells a reading's cone covers, for many readings at once.

The cone test is exact at each cell centre (distance and angle from the true sensor
position), but it only runs on candidates. Per direction bucket (72 of 5°) a template
lists the cell offsets, relative to the sensor's cell, that can lie in the cone for ANY
sensor position inside that cell and ANY direction inside the bucket. That set is a proven
superset (see `_template`), sorted by distance; at 5 mm cells it is about 80 cells against
600 in the disc of the reach. Templates are built once per map and stacked, padded to one
length, so that a view's readings (or many views') take theirs in one gather and are one
batch of numpy operations on (readings, template) arrays; the cells are handed out as flat
indices, which is what numpy indexes fastest.
"""

from __future__ import annotations

import math
from functools import cached_property, lru_cache
from typing import Sequence

import numpy as np

from exmor.maps.model import Reading, SensorModel
from exmor.maps.ray import RayCells, ray_cells
from exmor.maps.storage import Window
from exmor.maps.view import View, make_view

DIRECTION_BUCKETS = 72
"""Templates per turn: 5° each."""

_FAR = 1e9
"""mm: where the padding of a stacked template lies (beyond any reach)."""

_ANGLE_SLACK = 1e-9
"""Rounding slack on the template's bounds (rad, and cells of length): it must stay a
superset."""


class ConeCells:
    """The cells of the readings' cones that fall inside a window, one entry per
    (reading, cell) in reading order and, per reading, nearest first: which reading, the
    cell as a flat index (row * stride + col) into the window or its parents (see
    `Window`), the centre's distance from the sensor and its angle off the axis (rad,
    + to the left)."""

    def __init__(self, reading: np.ndarray, flat: np.ndarray, stride: int,
                 delta: np.ndarray, theta: np.ndarray, dropped: int) -> None:
        self.reading = reading
        self.flat = flat
        self.stride = stride
        self.delta = delta
        self.theta = theta
        self.dropped = dropped  # cells of these cones outside the window (static map)

    @cached_property
    def row(self) -> np.ndarray:
        return self.flat // self.stride

    @cached_property
    def col(self) -> np.ndarray:
        return self.flat % self.stride


@lru_cache(maxsize=32)
def cones_for(model: SensorModel, cell: float) -> Cones:
    """The cones of `model` on a lattice of `cell` mm, built once and shared: building the
    72 templates takes some 17 ms, longer than a short goal run's whole map."""
    return Cones(model, cell)


class Cones:
    """Cone and axis cells for one sensor model on one lattice (get one from `cones_for`;
    its arrays are read-only, since maps share them)."""

    def __init__(self, model: SensorModel, cell: float) -> None:
        self.model = model
        self.cell = float(cell)
        self.half_width = model.cone_width / 2.0
        self.tan_half = math.tan(self.half_width)
        self.bucket = math.tau / DIRECTION_BUCKETS
        self.half_diagonal = self.cell * math.sqrt(0.5)
        self.templates = [self._template(b * self.bucket) for b in range(DIRECTION_BUCKETS)]
        # The templates stacked and padded to one length, so that the readings take
        # theirs in one gather: offsets (row, column) and vectors (vx, vy), each
        # (2, 72, L). A pad entry lies so far away that no reach includes it.
        self.length = max(len(t) for t in self.templates)
        padded = np.zeros((DIRECTION_BUCKETS, self.length, 4))
        padded[:, :, 2:] = _FAR
        for b, template in enumerate(self.templates):
            padded[b, :len(template)] = template[:, :4]
        self.offsets = np.ascontiguousarray(padded[:, :, 1::-1].transpose(2, 0, 1)).astype(np.int64)
        self.vectors = np.ascontiguousarray(padded[:, :, 2:].transpose(2, 0, 1))
        for array in (self.offsets, self.vectors, *self.templates):
            array.setflags(write=False)
        self._flat_cache: dict[int, np.ndarray] = {}

    def __reduce__(self) -> tuple[object, tuple[SensorModel, float]]:
        # A copied map (the replay's checkpoints) shares them too.
        return cones_for, (self.model, self.cell)

    def view(self, views: Sequence[Sequence[Reading]], margin: int = 0) -> View:
        """The (checked) readings of `views` made ready (see `View`)."""
        return make_view(views, self.model, self.cell, DIRECTION_BUCKETS, margin)

    def _template(self, bucket_direction: float) -> np.ndarray:
        """(n, 5) float rows (column, row, vx, vy, |v|) of the candidate cells of one
        bucket, nearest first; (column, row) is the offset from the sensor's cell and v
        the vector (mm) from that cell's centre to the candidate's.

        With m the half diagonal of a cell: the true sensor lies within m of the sensor
        cell's centre, so a cell in the cone has |v| <= reach + m, and its direction
        differs from v's by at most asin(m/|v|); the axis differs from the bucket's
        direction by at most half a bucket. Hence a superset.
        """
        m = self.half_diagonal
        reach = self.model.reach + m
        n = math.ceil(reach / self.cell) + 1
        cols, rows = np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1))
        cols, rows = cols.ravel().astype(float), rows.ravel().astype(float)
        vx, vy = cols * self.cell, rows * self.cell
        length = np.hypot(vx, vy)
        off_axis = np.abs(np.angle(np.exp(1j * (np.arctan2(vy, vx) - bucket_direction))))
        spread = np.arcsin(np.minimum(1.0, m / np.maximum(length, 1e-12)))
        keep = (length <= reach + _ANGLE_SLACK * self.cell) & (
            (length <= m)
            | (off_axis <= self.half_width + self.bucket / 2 + spread + _ANGLE_SLACK))
        table = np.stack([cols, rows, vx, vy, length], axis=1)[keep]
        return table[np.argsort(table[:, 4], kind="stable")]

    def _flat_offsets(self, stride: int) -> np.ndarray:
        """The stacked templates' offsets as flat steps (row * stride + col) in an array
        `stride` cells wide (a handful of widths occur, each computed once)."""
        found = self._flat_cache.get(stride)
        if found is None:
            found = self.offsets[0] * stride + self.offsets[1]
            found.setflags(write=False)
            self._flat_cache[stride] = found
        return found

    def cone_cells(self, view: View, window: Window, *, parent: bool = False) -> ConeCells:
        """The cells of every reading's cone (out to the arc's far edge for a hit, to
        max_range for nothing seen) that lie in `window`, as flat indices into the
        window's parents if `parent`, else into the window itself.

        All readings at once on (k, L) arrays: each takes its bucket's whole stacked
        template; the exact test at the cell centres keeps what its reach and cone hold,
        and only those entries go on to the square root and the arctangent.
        """
        buckets = view.bucket
        # d from the true sensor to each candidate: v from the sensor cell's centre to
        # the candidate's, plus the sensor's offset to that centre.
        dx = self.vectors[0][buckets]
        dx += view.to_centre[:, :1]
        dy = self.vectors[1][buckets]
        dy += view.to_centre[:, 1:]
        direction = view.values[:, 2:3]
        cos_d, sin_d = np.cos(direction), np.sin(direction)
        along = dx * cos_d
        along += dy * sin_d
        across = dy * cos_d
        across -= dx * sin_d
        dx *= dx
        dy *= dy
        dx += dy
        d2 = dx
        inside = d2 <= (view.reach * view.reach)[:, None]
        inside &= np.abs(across) <= along * self.tan_half
        if self.model.min_range > 0:
            inside &= d2 >= self.model.min_range ** 2
        if parent:
            stride = window.stride
            ix0, iy0 = window.parent_corner()
        else:
            stride, ix0, iy0 = window.nx, window.ix0, window.iy0
        dropped = 0
        if window.clipped:
            col = self.offsets[1][buckets] + (view.cells[:, :1] - window.ix0)
            row = self.offsets[0][buckets] + (view.cells[:, 1:] - window.iy0)
            in_window = (col >= 0) & (col < window.nx) & (row >= 0) & (row < window.ny)
            dropped = int(np.count_nonzero(inside & ~in_window))
            inside &= in_window
            flat = (row + (window.iy0 - iy0)) * stride + (col + (window.ix0 - ix0))
        else:
            flat = self._flat_offsets(stride)[buckets]
            flat += (view.cells[:, 1:] - iy0) * stride + (view.cells[:, :1] - ix0)
        keep = inside.ravel().nonzero()[0]
        along = along.ravel()[keep]
        # A cell whose centre is the sensor itself lies on the axis (along may be -0.0
        # there, which arctan2 would turn into pi).
        theta = np.arctan2(across.ravel()[keep], np.where(along == 0.0, 0.0, along))
        return ConeCells(keep // self.length, flat.ravel()[keep], stride,
                         np.sqrt(d2.ravel()[keep]), theta, dropped)

    def ray_cells(self, view: View, window: Window) -> RayCells:
        """The cells along each reading's axis (see `exmor.maps.ray`)."""
        return ray_cells(self.model, self.cell, view.values, window)
