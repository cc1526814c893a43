"""Elfes 1987: probabilistic evidence in two arrays, Emp (seen empty) and Occ (occupied).

Each cell holds two numbers in [0, 1]. A reading spreads "empty" evidence over the cone
before R - eps and "occupied" evidence over the arc within eps of R; one view (a sample of
every chosen sensor) is combined in the four steps of the 1987 paper:

1. Emp <- 1 - (1 - Emp)(1 - p_E) over the empty cells of every reading;
2. per reading, O' = p_O (1 - Emp) on its arc, normalised so the arc sums to 1 (the
   reflector is somewhere on it; an arc whose every cell is now surely empty adds nothing);
3. Occ <- 1 - (1 - Occ)(1 - O'');
4. the displayed value is Occ where Occ >= Emp, else -Emp (0 = unknown).

Angles are in radians throughout. A reading of nothing seen spreads empty evidence out to
max_range, with max_range in the place of R - eps.
"""

from __future__ import annotations

import numpy as np

from exmor.maps.base import GridMap
from exmor.maps.model import SensorModel
from exmor.maps.storage import LayerSpec, Window


def empty_evidence(delta: np.ndarray, theta: np.ndarray, empty_end: np.ndarray,
                   model: SensorModel) -> np.ndarray:
    """p_E = (1 - ((delta - R_min)/(end - R_min))^2) (1 - (2 theta/omega)^2), where
    `empty_end` is R - eps for a hit (max_range for nothing seen); 0 outside
    R_min <= delta <= end and |theta| <= omega/2, and wherever end <= R_min (no empty
    region: common with IR, where R is a few cells; this guards the division)."""
    delta, theta = np.asarray(delta, float), np.asarray(theta, float)
    end = np.asarray(empty_end, float)
    span = end - model.min_range
    has_region = span > 0
    radial = 1.0 - ((delta - model.min_range) / np.where(has_region, span, 1.0)) ** 2
    angular = 1.0 - (2.0 * theta / model.cone_width) ** 2
    inside = has_region & (delta >= model.min_range) & (delta <= end) & (angular >= 0)
    return np.where(inside, radial * angular, 0.0)


def occupied_evidence(delta: np.ndarray, theta: np.ndarray, measured: np.ndarray,
                      model: SensorModel) -> np.ndarray:
    """p_O = (1 - ((delta - R)/eps)^2) (1 - (2 theta/omega)^2) for |delta - R| <= eps and
    |theta| <= omega/2, else 0."""
    delta, theta = np.asarray(delta, float), np.asarray(theta, float)
    radial = 1.0 - ((delta - np.asarray(measured, float)) / model.range_error) ** 2
    angular = 1.0 - (2.0 * theta / model.cone_width) ** 2
    return np.where((radial >= 0) & (angular >= 0), radial * angular, 0.0)


def display_value(emp: np.ndarray, occ: np.ndarray) -> np.ndarray:
    """Step 4: Occ where Occ >= Emp, else -Emp; in [-1, 1], 0 where nothing is known."""
    return np.where(occ >= emp, occ, -emp)


_NO_ARC = -1e6
"""mm: the measured distance put in for a reading of nothing seen, so that its "arc"
lies far behind the sensor and holds no cell."""

_TINY = 5e-324  # the smallest float above 0


class ElfesMap(GridMap):
    """Cells hold Emp and Occ; `value_image()` is the display value in [-1, 1]."""

    method = "elfes"
    layer_specs = (LayerSpec("emp", np.float64, 0.0), LayerSpec("occ", np.float64, 0.0))

    def _apply(self, table: np.ndarray, window: Window) -> int:
        # The same arithmetic as `empty_evidence` and `occupied_evidence`, cell for cell,
        # with the per-reading terms computed once per reading and gathered in one step.
        model = self.model
        cells = self.cones.cone_cells(table, window)
        distance = table[:, 3]
        seen = distance <= model.max_range
        empty_end = np.where(seen, distance - model.range_error, model.max_range)
        span = empty_end - model.min_range
        has_region = span > 0
        terms = np.empty((4, len(table)))
        terms[0] = np.where(has_region, span, 1.0)
        terms[1] = np.where(has_region, empty_end, -1.0)  # no empty region: no cell
        terms[2] = np.where(seen, distance, _NO_ARC)  # nothing seen: no cell on an arc
        terms[3] = model.range_error
        per_cell = terms[:, cells.reading]
        delta = cells.delta
        angular = 2.0 * cells.theta
        angular /= model.cone_width
        angular *= angular
        np.subtract(1.0, angular, out=angular)
        np.maximum(angular, 0.0, out=angular)  # outside the cone's angle: no evidence
        radial = np.empty((2, delta.size))
        np.subtract(delta, model.min_range, out=radial[0])
        np.subtract(delta, per_cell[2], out=radial[1])
        radial /= per_cell[[0, 3]]
        radial *= radial
        np.subtract(1.0, radial, out=radial)
        radial *= angular
        p_empty, p_occupied = radial
        e = (p_empty > 0) & (delta <= per_cell[1])
        if model.min_range > 0:
            e &= delta >= model.min_range
        emp, occ = window.layers["emp"], window.layers["occ"]

        # Step 1: every reading's empty evidence, before any arc is weighed.
        not_empty = 1.0 - emp
        np.multiply.at(not_empty.reshape(-1), cells.flat[e], 1.0 - p_empty[e])
        now_empty = np.subtract(1.0, not_empty, out=not_empty)
        emp[...] = now_empty

        # Step 2: each arc weighed by how little this view left it empty, normalised.
        a = (p_occupied > 0).nonzero()[0]
        if not a.size:
            return cells.dropped  # no arc: Occ stays as it is
        flat, owner = cells.flat[a], cells.reading[a]
        weighed = 1.0 - now_empty.reshape(-1)[flat]
        weighed *= p_occupied[a]
        arc_sum = np.bincount(owner, weights=weighed, minlength=len(table))
        # An arc's sum is 0 only if all its terms are (they are >= 0): 0 / tiny is 0.
        np.maximum(arc_sum, _TINY, out=arc_sum)
        weighed /= arc_sum[owner]

        # Step 3.
        not_occupied = np.subtract(1.0, occ)
        np.multiply.at(not_occupied.reshape(-1), flat, 1.0 - weighed)
        occ[...] = np.subtract(1.0, not_occupied, out=not_occupied)
        return cells.dropped

    def _value(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return display_value(layers["emp"], layers["occ"])

    def _probability(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return (1.0 + self._value(layers)) / 2.0

    def _known(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return (layers["emp"] > 0) | (layers["occ"] > 0)
