"""Views of readings made ready for the grid: checked when given, then each reading's own
terms computed for many views at once.

A view (one sample of every chosen sensor) has six or eight readings, and a numpy call
costs about a microsecond whatever the size of its arrays. So a map keeps the views it is
given and applies them together when it is read (or every `BATCH_ENTRIES`): the
per-reading terms below, and the cone work after them, are then a few dozen numpy calls
for dozens of views instead of for each.
"""

from __future__ import annotations

import math
from itertools import chain
from typing import Sequence

import numpy as np

from exmor.maps.model import Reading, SensorModel

BATCH_ENTRIES = 15_000
"""How many (reading, template cell) entries a map gathers before it applies its views
(any read applies them at once): 187 readings at 5 mm cells, 23 views of 8. The batch's
arrays then stay under 128 KB, which the C allocator hands out from memory it holds;
larger ones are mapped afresh each time, and their page faults cost more than the
batching saves (measured: 24 views of 8 readings 34 µs a view, 32 views 43 µs)."""

BATCH_SPAN = 128
"""Cells: the widest box of windows applied together. A robot that travels far between
two reads has its views applied in several boxes, so that no window grows with the
distance travelled (128 cells is one tile of a dynamic map)."""


def checked(readings: Sequence[Reading]) -> tuple[Reading, ...]:
    """The readings as a tuple (a copy: the caller may reuse its list), refused if a value
    makes no sense."""
    readings = tuple(readings)
    isfinite = math.isfinite
    for x, y, direction, distance in readings:
        if not (isfinite(x) and isfinite(y) and isfinite(direction)):
            raise ValueError("a reading's position and direction must be finite numbers")
        if not distance >= 0.0:
            raise ValueError("a reading's distance must be >= 0 mm or math.inf")
    return readings


class View:
    """The readings of one or more views, in order, as (k,) arrays: `values` (k, 4) as
    given (x, y, direction, distance); `reach`, how far a reading's evidence goes (a
    hit's arc's far edge, max_range for nothing seen); `cells`, each sensor's lattice
    cell (ix, iy), (k, 2); `to_centre`, the vector from the sensor to that cell's centre
    (x, y), (k, 2); `bucket`, its direction bucket; `owner`, which view it belongs to.
    `bounds` are the cells [ix0, ix1) x [iy0, iy1) the readings can touch, the box
    round every view's window (`boxes`): a dynamic map's bounds, the box round all the
    windows it opened, grow by exactly what they grew by one view at a time."""

    __slots__ = ("values", "reach", "cells", "to_centre", "bucket", "owner", "bounds",
                 "boxes")

    def __init__(self, values: np.ndarray, reach: np.ndarray, cells: np.ndarray,
                 to_centre: np.ndarray, bucket: np.ndarray, owner: np.ndarray,
                 bounds: tuple[int, int, int, int], boxes: list[list[int]]) -> None:
        self.values = values
        self.reach = reach
        self.cells = cells
        self.to_centre = to_centre
        self.bucket = bucket
        self.owner = owner
        self.bounds = bounds
        self.boxes = boxes  # each view's own bounds

    def __len__(self) -> int:
        return len(self.values)

    def view_ends(self, reading: np.ndarray) -> list[int]:
        """For entries of the readings `reading` (indices into this view, in order), where
        each view's entries end: view v's are [ends[v - 1], ends[v])."""
        return np.searchsorted(self.owner[reading],
                               np.arange(1, len(self.boxes) + 1)).tolist()

    def split(self, span: int = BATCH_SPAN) -> list[View]:
        """The views in consecutive groups whose box of bounds is at most `span` cells
        wide and high (one group while the robot stays within it)."""
        groups = []
        first, box = 0, self.boxes[0]
        for index, (x0, y0, x1, y1) in enumerate(self.boxes[1:], start=1):
            merged = [min(box[0], x0), min(box[1], y0), max(box[2], x1), max(box[3], y1)]
            if merged[2] - merged[0] > span or merged[3] - merged[1] > span:
                groups.append((first, index, box))
                first, box = index, [x0, y0, x1, y1]
            else:
                box = merged
        groups.append((first, len(self.boxes), box))
        if len(groups) == 1:
            return [self]
        return [self._part(first, end, tuple(box)) for first, end, box in groups]

    def _part(self, first: int, end: int, bounds: tuple[int, ...]) -> View:
        """Views first..end-1, bounded by `bounds`."""
        rows = slice(*np.searchsorted(self.owner, (first, end)).tolist())
        return View(self.values[rows], self.reach[rows], self.cells[rows],
                    self.to_centre[rows], self.bucket[rows], self.owner[rows] - first,
                    bounds, self.boxes[first:end])  # type: ignore[arg-type]


def make_view(views: Sequence[Sequence[Reading]], model: SensorModel, cell: float,
              buckets: int, margin: int = 0) -> View:
    """One `View` of the (checked) readings of `views`, on a lattice of `cell` mm with
    `buckets` direction buckets per turn; `margin` widens the bounds by cells a method
    reads around them."""
    counts = [len(readings) for readings in views]
    if not counts or 0 in counts:
        raise ValueError("a batch needs views, and every view at least one reading")
    total = sum(counts)
    values = np.fromiter(chain.from_iterable(chain.from_iterable(views)), dtype=float,
                         count=4 * total).reshape(total, 4)
    distance = values[:, 3]
    reach = np.where(distance <= model.max_range, distance + model.range_error,
                     model.max_range)
    corner = np.floor(values[:, :2] / cell)
    to_centre = (corner + 0.5) * cell - values[:, :2]
    bucket = np.rint(values[:, 2] / (math.tau / buckets)).astype(np.int64) % buckets
    owner = np.repeat(np.arange(len(counts)), counts)
    # Each view's bounds, then their box.
    far = (reach + cell)[:, None]
    starts = np.cumsum([0] + counts[:-1])
    low = np.floor(np.minimum.reduceat(values[:, :2] - far, starts) / cell) - margin
    high = np.floor(np.maximum.reduceat(values[:, :2] + far, starts) / cell) + 1 + margin
    boxes = np.hstack([low, high]).astype(int).tolist()
    bounds = (min(b[0] for b in boxes), min(b[1] for b in boxes),
              max(b[2] for b in boxes), max(b[3] for b in boxes))
    return View(values, reach, corner.astype(np.int64), to_centre, bucket, owner, bounds,
                boxes)
