"""The log-odds occupancy grid (Elfes 1989; Thrun's inverse sensor model), a fourth method.

Each cell holds l = log(p / (1 - p)), 0 = unknown (prior 0.5). A reading adds
log(p_occ / (1 - p_occ)) to the cells of its arc (within eps of R) and
log(p_free / (1 - p_free)) to the cells of its cone before R - eps (to max_range when
nothing was seen), minus the prior's l0 = 0; l is clamped so that a cell can change its
mind again. Offered next to Elfes 1987, not in its place: it is what most robots use now.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from exmor.maps.base import GridMap
from exmor.maps.model import SensorModel
from exmor.maps.storage import LayerSpec, Window
from exmor.maps.view import View

P_OCCUPIED = 0.7
P_FREE = 0.35
CLAMP = 4.0  # |l| at most: p within [0.018, 0.982]


def logit(p: float) -> float:
    return math.log(p / (1.0 - p))


class LogOddsMap(GridMap):
    """Cells hold the log odds l (`value_image()`); known = some evidence (l != 0)."""

    method = "log-odds"
    layer_specs = (LayerSpec("log_odds", np.float32, 0.0),)

    def __init__(self, *, p_occupied: float = P_OCCUPIED, p_free: float = P_FREE,
                 clamp: float = CLAMP, **settings: Any) -> None:
        if not (0.5 < p_occupied < 1.0 and 0.0 < p_free < 0.5 and clamp > 0):
            raise ValueError("log-odds needs 0.5 < p_occupied < 1, 0 < p_free < 0.5 and a "
                             "clamp > 0")
        super().__init__(**settings)
        self.l_occupied = logit(p_occupied)
        self.l_free = logit(p_free)
        self.clamp = float(clamp)

    def _apply(self, view: View, window: Window) -> int:
        # The cones of many views at once, then per view only the sum and its clamp on
        # the cells it touched: a cell is clamped, and rounded to the layer's float32,
        # after each view, as when the views come one at a time.
        model: SensorModel = self.model
        cells = self.cones.cone_cells(view, window)
        measured = view.values[cells.reading, 3]
        hit = measured <= model.max_range
        arc = hit & (np.abs(cells.delta - np.where(hit, measured, 0.0)) <= model.range_error)
        free = ~arc & np.where(hit, cells.delta <= measured - model.range_error, True)
        change = np.where(arc, self.l_occupied, np.where(free, self.l_free, 0.0))
        layer = window.layers["log_odds"]
        total = layer.astype(np.float64)
        flat = total.reshape(-1)
        start = 0
        for end in view.view_ends(cells.reading):
            if end > start:
                touched = cells.flat[start:end]
                np.add.at(flat, touched, change[start:end])
                summed = np.clip(flat[touched], -self.clamp, self.clamp)
                flat[touched] = summed.astype(np.float32)
            start = end
        layer[...] = total
        return cells.dropped

    def _value(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return layers["log_odds"].astype(np.float64)

    def _probability(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return 1.0 - 1.0 / (1.0 + np.exp(layers["log_odds"].astype(np.float64)))

    def _known(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return layers["log_odds"] != 0
