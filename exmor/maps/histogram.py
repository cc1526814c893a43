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



def grow(certainty: np.ndarray, cells: np.ndarray, stride: int) -> np.ndarray:
    """The growth-rate operator's new values at the flat indices `cells` of `certainty`,
    a flat int array of rows `stride` wide with a border of zeros (so that a neighbour
    beyond the cells counts as 0): centre + 0.5 x the eight neighbours, rounded down, at
    most 15. Every value is computed from the array as it stands."""
    neighbours = np.array([dr * stride + dc for dr in (-1, 0, 1) for dc in (-1, 0, 1)
                           if dr or dc])
    around = certainty[cells[:, None] + neighbours].sum(axis=1)
    return np.minimum(MAX_CERTAINTY, certainty[cells] + around // 2)


class HistogramMap(GridMap):
    """Cells hold a certainty 0..15 (`value_image()`), and whether a ray ever touched
    them (an untouched cell is unknown, a touched cell at 0 is free)."""

    method = "borenstein-koren"
    layer_specs = (LayerSpec("certainty", np.uint8, 0), LayerSpec("touched", np.bool_, False))
    window_margin = 1  # the growth operator reads the neighbours of the hit cells

    def _apply(self, view: View, window: Window) -> int:
        # The axis cells of many views at once, then per view its decrements (clipped
        # at 0), its increments (clipped at 15) and the growth of its hit cells, as one
        # view at a time does them, on one int16 copy of the box of their windows, with
        # a border of zeros: where a window ends at a static map's edge, a neighbour
        # beyond it counts as 0 (inside a map, a hit's neighbours lie in its window).
        ray = self.cones.ray_cells(view, window)
        stored, touched = window.layers["certainty"], window.layers["touched"]
        padded = np.zeros((window.ny + 2, window.nx + 2), dtype=np.int16)
        padded[1:-1, 1:-1] = stored
        certainty = padded.reshape(-1)
        stride = window.nx + 2
        line = (ray.line_row + 1) * stride + (ray.line_col + 1)
        hit = (ray.hit_row + 1) * stride + (ray.hit_col + 1)
        line_start = hit_start = 0
        for line_end, hit_end in zip(view.view_ends(ray.line_reading),
                                     view.view_ends(ray.hit_reading)):
            cells = line[line_start:line_end]
            if cells.size:
                np.subtract.at(certainty, cells, np.int16(DECREMENT))
                certainty[cells] = np.maximum(certainty[cells], 0)
            cells = hit[hit_start:hit_end]
            if cells.size:
                np.add.at(certainty, cells, np.int16(INCREMENT))
                certainty[cells] = np.minimum(certainty[cells], MAX_CERTAINTY)
                cells = np.unique(cells)
                certainty[cells] = grow(certainty, cells, stride)
            line_start, hit_start = line_end, hit_end
        stored[...] = padded[1:-1, 1:-1]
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
