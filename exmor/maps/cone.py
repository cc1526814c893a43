"""Which cells a reading covers: the cells of its cone, and the cells along its axis.

The cone test is exact at each cell centre (distance and angle from the true sensor
position), but it only runs on candidates. Per direction bucket (72 of 5°) a template
lists the cell offsets, relative to the sensor's cell, that can lie in the cone for ANY
sensor position inside that cell and ANY direction inside the bucket. That set is a proven
superset (see `_template`), sorted by distance so that a short reading takes a prefix of
it; at 5 mm cells it is about 80 cells against 600 in the disc of the reach. Templates are
built once per map; a tick's readings are then one batch of numpy operations.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from exmor.maps.model import SensorModel
from exmor.maps.storage import Window

DIRECTION_BUCKETS = 72
"""Templates per turn: 5° each."""

_ANGLE_SLACK = 1e-9
"""Rounding slack on the template's bounds (rad, and cells of length): it must stay a
superset."""


@dataclass
class ConeCells:
    """The cells of a batch of readings' cones that fall inside a window, one entry per
    (reading, cell): which reading, the window row and column, and the cell centre's
    distance and angle off the axis (rad) as the sensor sees it."""

    reading: np.ndarray
    row: np.ndarray
    col: np.ndarray
    delta: np.ndarray
    along: np.ndarray  # mm along the axis
    across: np.ndarray  # mm off the axis, + to the left
    dropped: int  # cells of these cones outside the window (outside a static map)

    @cached_property
    def theta(self) -> np.ndarray:
        """The angle off the axis, rad (computed only for the methods that need it). A cell
        whose centre is the sensor itself lies on the axis (along may be -0.0 there, which
        arctan2 would turn into pi)."""
        along = np.where(self.along == 0.0, 0.0, self.along)
        return np.arctan2(self.across, along)


@dataclass(frozen=True)
class RayCells:
    """Per reading, the cells on its axis from the sensor up to the hit (excluded), and
    the hit's cell (for readings that saw something)."""

    line_reading: np.ndarray
    line_row: np.ndarray
    line_col: np.ndarray
    hit_reading: np.ndarray
    hit_row: np.ndarray
    hit_col: np.ndarray
    dropped: int


class Cones:
    """Cone and axis cells for one sensor model on one lattice."""

    def __init__(self, model: SensorModel, cell: float) -> None:
        self.model = model
        self.cell = float(cell)
        self.half_width = model.cone_width / 2.0
        self.tan_half = math.tan(self.half_width)
        self.bucket = math.tau / DIRECTION_BUCKETS
        self.half_diagonal = self.cell * math.sqrt(0.5)
        self.templates = [self._template(b * self.bucket) for b in range(DIRECTION_BUCKETS)]
        self.template_lengths = [t[:, 4].tolist() for t in self.templates]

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

    def window_bounds(self, table: np.ndarray, margin: int = 0) -> tuple[int, int, int, int]:
        """The cells [ix0, ix1) x [iy0, iy1) that a batch of readings can touch."""
        model = self.model
        distance = table[:, 3]
        reach = np.where(distance <= model.max_range, distance + model.range_error,
                         model.max_range)[:, None] + self.cell
        (x_lo, y_lo), (x_hi, y_hi) = ((table[:, :2] - reach).min(axis=0).tolist(),
                                      (table[:, :2] + reach).max(axis=0).tolist())
        c = self.cell
        return (math.floor(x_lo / c) - margin, math.floor(y_lo / c) - margin,
                math.floor(x_hi / c) + 1 + margin, math.floor(y_hi / c) + 1 + margin)

    def cone_cells(self, table: np.ndarray, window: Window) -> ConeCells:
        """The cells of every reading's cone (out to the arc's far edge for a hit, to
        max_range for nothing seen) that lie in `window`."""
        model = self.model
        x, y, direction, distance = table[:, 0], table[:, 1], table[:, 2], table[:, 3]
        reach = np.where(distance <= model.max_range, distance + model.range_error,
                         model.max_range)
        buckets = np.rint(direction * (1.0 / self.bucket)).astype(np.int64) % DIRECTION_BUCKETS
        # Each template is sorted by distance: keep the prefix this reading can reach.
        parts = []
        for b, r in zip(buckets.tolist(), (reach + self.half_diagonal).tolist()):
            template = self.templates[b]
            parts.append(template[:bisect_right(self.template_lengths[b], r)])
        candidates = np.concatenate(parts)
        reading = np.repeat(np.arange(len(table)), [len(p) for p in parts])
        sensor_ix, sensor_iy = np.floor(x / self.cell), np.floor(y / self.cell)
        dx = candidates[:, 2] + ((sensor_ix + 0.5) * self.cell - x)[reading]
        dy = candidates[:, 3] + ((sensor_iy + 0.5) * self.cell - y)[reading]
        cos_d, sin_d = np.cos(direction)[reading], np.sin(direction)[reading]
        along = dx * cos_d + dy * sin_d
        across = dy * cos_d - dx * sin_d
        d2 = dx * dx + dy * dy
        inside = (d2 <= (reach * reach)[reading]) & (np.abs(across) <= along * self.tan_half)
        if model.min_range > 0:
            inside &= d2 >= model.min_range ** 2
        keep = np.flatnonzero(inside)
        reading = reading[keep]
        ix = (sensor_ix[reading] + candidates[keep, 0]).astype(np.int64)
        iy = (sensor_iy[reading] + candidates[keep, 1]).astype(np.int64)
        dropped = 0
        if window.clipped:
            in_window = window.contains(ix, iy)
            dropped = int(in_window.size - np.count_nonzero(in_window))
            keep, reading, ix, iy = keep[in_window], reading[in_window], ix[in_window], iy[in_window]
        return ConeCells(
            reading=reading,
            row=iy - window.iy0,
            col=ix - window.ix0,
            delta=np.sqrt(d2[keep]),
            along=along[keep],
            across=across[keep],
            dropped=dropped,
        )

    def ray_cells(self, table: np.ndarray, window: Window) -> RayCells:
        """The cells along each reading's axis, sampled every quarter cell: from
        min_range up to the measured distance for a hit (whose cell is the hit, unless
        it lies nearer than min_range), to max_range for nothing seen."""
        model = self.model
        x, y, direction, distance = table[:, 0], table[:, 1], table[:, 2], table[:, 3]
        seen = distance <= model.max_range
        length = np.where(seen, distance, model.max_range)
        step = self.cell / 4.0
        t = np.arange(math.floor(float(length.max()) / step) + 1) * step
        cos_d, sin_d = np.cos(direction), np.sin(direction)
        inv = 1.0 / self.cell
        ix = np.floor((x[:, None] + cos_d[:, None] * t) * inv).astype(np.int64)
        iy = np.floor((y[:, None] + sin_d[:, None] * t) * inv).astype(np.int64)
        hit_at = np.where(seen, distance, 0.0)
        hit_ix = np.floor((x + hit_at * cos_d) * inv).astype(np.int64)
        hit_iy = np.floor((y + hit_at * sin_d) * inv).astype(np.int64)
        valid = (t >= model.min_range) & (t < length[:, None])
        repeat = np.zeros_like(valid)  # the same cell as the valid sample before
        repeat[:, 1:] = (ix[:, 1:] == ix[:, :-1]) & (iy[:, 1:] == iy[:, :-1]) & valid[:, :-1]
        line = valid & ~repeat
        line &= ~(seen[:, None] & (ix == hit_ix[:, None]) & (iy == hit_iy[:, None]))
        line_reading, sample = np.nonzero(line)
        line_ix, line_iy = ix[line_reading, sample], iy[line_reading, sample]
        hit_reading = np.flatnonzero(seen & (distance >= model.min_range))
        hit_ix, hit_iy = hit_ix[hit_reading], hit_iy[hit_reading]
        dropped = 0
        if window.clipped:
            line_in = window.contains(line_ix, line_iy)
            hit_in = window.contains(hit_ix, hit_iy)
            dropped = int(line_in.size - np.count_nonzero(line_in)
                          + hit_in.size - np.count_nonzero(hit_in))
            line_reading, line_ix, line_iy = (line_reading[line_in], line_ix[line_in],
                                              line_iy[line_in])
            hit_reading, hit_ix, hit_iy = hit_reading[hit_in], hit_ix[hit_in], hit_iy[hit_in]
        return RayCells(
            line_reading=line_reading,
            line_row=line_iy - window.iy0,
            line_col=line_ix - window.ix0,
            hit_reading=hit_reading,
            hit_row=hit_iy - window.iy0,
            hit_col=hit_ix - window.ix0,
            dropped=dropped,
        )
