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
from exmor.maps.cone import ConeCells
from exmor.maps.model import SensorModel
from exmor.maps.storage import LayerSpec, Window
from exmor.maps.view import View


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
    """Cells hold Emp and Occ; `value_image()` is the display value in [-1, 1].

    They are stored as 1 - Emp and 1 - Occ, the numbers steps 1 and 3 multiply, so that
    an update changes them in place; `layers()` hands out Emp and Occ."""

    method = "elfes"
    layer_specs = (LayerSpec("not_empty", np.float64, 1.0),
                   LayerSpec("not_occupied", np.float64, 1.0))

    def _assemble(self) -> dict[str, np.ndarray]:
        return {"emp": 1.0 - self.store.assemble("not_empty"),
                "occ": 1.0 - self.store.assemble("not_occupied")}

    def _apply(self, view: View, window: Window) -> int:
        # All the views' cones at once. Step 1 commutes across views and step 3 reads
        # nothing this update writes, so only step 2 is taken view by view: each view's
        # arcs read 1 - Emp once its own and the earlier views' empty evidence is in,
        # and before any later view's. The products are formed in the order a
        # view-by-view update forms them.
        cells = self.cones.cone_cells(view, window, parent=True)
        if cells.flat.size:
            self._spread(view, cells, window)
        return cells.dropped

    def _spread(self, view: View, cells: ConeCells, window: Window) -> None:
        """Steps 1-3 for the cone cells of many views (see `_apply`)."""
        # The same arithmetic as `empty_evidence` and `occupied_evidence`, cell for cell,
        # with the per-reading terms computed once per reading and gathered in one step.
        model = self.model
        distance = view.values[:, 3]
        seen = distance <= model.max_range
        empty_end = np.where(seen, distance - model.range_error, model.max_range)
        span = empty_end - model.min_range
        has_region = span > 0
        terms = np.empty((4, len(distance)))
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
        not_empty = window.flat_parent("not_empty")
        empty_flat = cells.flat[e]
        empty_factor = 1.0 - p_empty[e]
        a = (p_occupied > 0).nonzero()[0]
        if not a.size:  # no arc: step 1 only
            np.multiply.at(not_empty, empty_flat, empty_factor)
            return

        # Step 1 up to each view with an arc, then 1 - Emp on that view's arcs.
        arc_flat = cells.flat[a]
        seen_empty = []
        done = start = 0
        for stop, end in zip(view.view_ends(cells.reading[e]),
                             view.view_ends(cells.reading[a])):
            if end > start:
                np.multiply.at(not_empty, empty_flat[done:stop], empty_factor[done:stop])
                seen_empty.append(not_empty[arc_flat[start:end]])
                done = stop
            start = end
        np.multiply.at(not_empty, empty_flat[done:], empty_factor[done:])

        # Step 2: each arc weighed by how little its view left it empty, normalised.
        # 1 - Emp as Emp holds it: a cell whose Emp is 1.0 (1 - Emp below 2^-53) is
        # surely empty, as the map shows it, and takes no share of the arc.
        weighed = np.subtract(1.0, np.concatenate(seen_empty))
        np.subtract(1.0, weighed, out=weighed)
        weighed *= p_occupied[a]
        arc_owner = cells.reading[a]
        arc_sum = np.bincount(arc_owner, weights=weighed, minlength=len(distance))
        # An arc's sum is 0 only if all its terms are (they are >= 0): 0 / tiny is 0.
        np.maximum(arc_sum, _TINY, out=arc_sum)
        weighed /= arc_sum[arc_owner]

        # Step 3.
        np.multiply.at(window.flat_parent("not_occupied"), arc_flat, 1.0 - weighed)

    def _value(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return display_value(layers["emp"], layers["occ"])

    def _probability(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return (1.0 + self._value(layers)) / 2.0

    def _known(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return (layers["emp"] > 0) | (layers["occ"] > 0)
