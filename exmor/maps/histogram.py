"""Borenstein & Koren 1990/91: the histogram grid (HIMM).

Each cell holds an integer certainty 0..15, starting at 0. A reading touches one ray only:
the cell on the sensor axis at the measured distance gains 3, the cells on the line from the
sensor to it lose 1, clipped to 0..15; a reading of nothing seen decrements the ray out to
max_range and increments nothing. The growth-rate operator then lifts each incremented cell
to the weighted sum of its 3 x 3 neighbourhood (1.0 at the centre, which holds the
incremented value, 0.5 at the eight neighbours), clipped to 15 and rounded down, so that
evidence next to evidence grows fast: an isolated cell goes 0, 3, 6, ... 15, while a first
hit next to a cell of 10 goes straight to 3 + 5 = 8.

One view is applied as one step, so that the result does not depend on the order of the
sensors: all decrements (clip at 0), then all increments (clip at 15), then the growth of
every incremented cell from those values.
"""

from __future__ import annotations

import numpy as np

from exmor.maps.base import UNKNOWN_PROBABILITY, GridMap
from exmor.maps.storage import LayerSpec, Window
from exmor.maps.view import View

MAX_CERTAINTY = 15
INCREMENT = 3
DECREMENT = 1
NEIGHBOUR_WEIGHT = 0.5  # applied as an integer halving (// 2) of the neighbours' sum



def grow(certainty: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """The growth-rate operator's new values at (rows, cols) of `certainty` (an int
    array; neighbours outside it count as 0): centre + 0.5 x the eight neighbours,
    rounded down, at most 15."""
    ny, nx = certainty.shape
    padded = np.zeros((ny + 2, nx + 2), dtype=np.int64)  # np.pad costs ten times this
    padded[1:-1, 1:-1] = certainty
    rows, cols = rows + 1, cols + 1
    neighbours = np.zeros(rows.shape, dtype=np.int64)
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            if dr or dc:
                neighbours += padded[rows + dr, cols + dc]
    centre = padded[rows, cols]
    return np.minimum(MAX_CERTAINTY, centre + neighbours // 2)


class HistogramMap(GridMap):
    """Cells hold a certainty 0..15 (`value_image()`), and whether a ray ever touched
    them (an untouched cell is unknown, a touched cell at 0 is free)."""

    method = "borenstein-koren"
    layer_specs = (LayerSpec("certainty", np.uint8, 0), LayerSpec("touched", np.bool_, False))
    window_margin = 1  # the growth operator reads the neighbours of the hit cells

    def _apply(self, view: View, window: Window) -> int:
        ray = self.cones.ray_cells(view, window)
        stored, touched = window.layers["certainty"], window.layers["touched"]
        certainty = stored.astype(np.int16)
        np.subtract.at(certainty, (ray.line_row, ray.line_col), np.int16(DECREMENT))
        np.maximum(certainty, 0, out=certainty)
        np.add.at(certainty, (ray.hit_row, ray.hit_col), np.int16(INCREMENT))
        np.minimum(certainty, MAX_CERTAINTY, out=certainty)
        if ray.hit_row.size:
            flat = np.unique(ray.hit_row * window.nx + ray.hit_col)
            rows, cols = flat // window.nx, flat % window.nx
            certainty[rows, cols] = grow(certainty, rows, cols)
        stored[...] = certainty
        touched[ray.line_row, ray.line_col] = True
        touched[ray.hit_row, ray.hit_col] = True
        return ray.dropped

    def _value(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return layers["certainty"].copy()

    def _probability(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        prob = layers["certainty"] / float(MAX_CERTAINTY)
        return np.where(layers["touched"], prob, UNKNOWN_PROBABILITY)

    def _known(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return layers["touched"].copy()
