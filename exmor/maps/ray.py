"""Which cells a reading's axis crosses: the line from the sensor to the hit, and the hit's
cell (the histogram grid's one-ray update)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from exmor.maps.model import SensorModel
from exmor.maps.storage import Window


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


def ray_cells(model: SensorModel, cell: float, table: np.ndarray, window: Window) -> RayCells:
    """The cells along each reading's axis (`table` rows x, y, direction, distance, ...),
    sampled every quarter cell: from min_range up to the measured distance for a hit
    (whose cell is the hit, unless it lies nearer than min_range), to max_range for
    nothing seen."""
    x, y, direction, distance = table[:, 0], table[:, 1], table[:, 2], table[:, 3]
    seen = distance <= model.max_range
    length = np.where(seen, distance, model.max_range)
    step = cell / 4.0
    t = np.arange(math.floor(float(length.max()) / step) + 1) * step
    cos_d, sin_d = np.cos(direction), np.sin(direction)
    inv = 1.0 / cell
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
