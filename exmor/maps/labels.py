"""Beckerman & Oblow 1990: four labels per cell, combined by a lattice, then relabelled.

Not probabilistic. A cell is unknown, empty, occupied or conflict. The labels form the
lattice of subsets of {empty, occupied}: unknown < empty, occupied < conflict, so a label
is two bits and combining two labels is their join, a bitwise OR (empty | occupied =
conflict). OR is commutative, associative and idempotent, so the raw labels do not depend
on the order of the readings.

A reading labels the cells of its cone before R - eps empty (out to max_range when nothing
was seen) and the cells within eps of R occupied: its arc. Each cell also counts how often
it was seen empty and occupied, and keeps the nearest distance it was seen empty from and
occupied from; the map keeps every distinct arc (a set: order free again).

The systematic errors of a wide cone show up as patterns of conflict cells, which a
relabelling pass resolves (`relabel`); the paper's own text is not at hand, so these rules
are a reconstruction of what it describes (see docs/maps.md):

1. overhang: a conflict cell seen empty from nearer than it was ever seen occupied becomes
   empty (the nearer view has the narrower cone: the arc of the farther one overhung the
   object);
2. consistent labelling, every arc keeps at least one non-empty cell (its reflector is
   somewhere): if rule 1 would empty a whole arc, the arc's cells seen empty from the
   farthest (the weakest empty evidence) go back to conflict, unresolved: the reading
   contradicts the others (an echo that came back too long), nothing says where it hit;
3. if rule 1 emptied only some cells of an arc, its remaining conflict cells become
   occupied: the reflector is among them;
4. whatever else is conflict stays conflict, and is shown as such.

All rules read the labels as they stand after rule 1, so the outcome, too, is free of
any order. The pass runs on demand (drawing, scoring, export), never per update.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from exmor.maps.base import UNKNOWN_PROBABILITY, GridMap, applied_first
from exmor.maps.storage import LayerSpec, Window
from exmor.maps.view import View

UNKNOWN, EMPTY, OCCUPIED, CONFLICT = 0, 1, 2, 3
LABEL_NAMES = ("unknown", "empty", "occupied", "conflict")

_KEY_SHIFT = np.int64(1 << 31)  # (ix + 2^30) * 2^31 + (iy + 2^30) fits an int64
_KEY_OFFSET = np.int64(1 << 30)


def join(a: int | np.ndarray, b: int | np.ndarray) -> int | np.ndarray:
    """The lattice join of two labels (or arrays of labels): a bitwise OR."""
    return a | b


def relabel(labels: np.ndarray, near_empty: np.ndarray, near_occupied: np.ndarray,
            arcs: Sequence[np.ndarray]) -> np.ndarray:
    """The resolved labels, by the rules of this module's docstring.

    `labels`, `near_empty`, `near_occupied` are dense images; each arc is an array of
    flat indices into them (the cells one reading labelled occupied).
    """
    lengths = [len(arc) for arc in arcs]
    flat = np.concatenate(arcs).astype(np.intp) if arcs else np.zeros(0, np.intp)
    return relabel_flat(labels, near_empty, near_occupied, flat,
                        np.repeat(np.arange(len(arcs)), lengths))


def relabel_flat(labels: np.ndarray, near_empty: np.ndarray, near_occupied: np.ndarray,
                 flat: np.ndarray, owner: np.ndarray) -> np.ndarray:
    """`relabel` with all arcs in one array: cell `flat[k]` belongs to arc `owner[k]`."""
    resolved = labels.copy()
    overhang = (labels == CONFLICT) & (near_empty < near_occupied)
    resolved[overhang] = EMPTY
    if not flat.size:
        return resolved
    n_arcs = int(owner.max()) + 1
    after_overhang = resolved.ravel().copy()
    emptied = after_overhang[flat] == EMPTY
    n_emptied = np.bincount(owner, weights=emptied, minlength=n_arcs)
    n_kept = np.bincount(owner, weights=~emptied, minlength=n_arcs)
    out = resolved.reshape(-1)

    wiped = n_kept == 0  # rule 2
    if wiped.any():
        seen_from = near_empty.ravel()[flat]
        farthest = np.full(n_arcs, -np.inf)
        np.maximum.at(farthest, owner, seen_from)
        restore = wiped[owner] & (seen_from == farthest[owner])
        out[flat[restore]] = CONFLICT

    partial = (n_emptied > 0) & (n_kept > 0)  # rule 3
    promote = partial[owner] & (after_overhang[flat] == CONFLICT)
    out[flat[promote]] = OCCUPIED
    return resolved


class LabelMap(GridMap):
    """Cells hold a raw label, counts and nearest sightings; `value_image()` is the
    resolved label (0 unknown, 1 empty, 2 occupied, 3 conflict)."""

    method = "beckerman-oblow"
    layer_specs = (
        LayerSpec("label", np.uint8, UNKNOWN),
        LayerSpec("seen_empty", np.uint32, 0),
        LayerSpec("seen_occupied", np.uint32, 0),
        LayerSpec("near_empty", np.float32, np.inf),
        LayerSpec("near_occupied", np.float32, np.inf),
    )

    def __init__(self, **settings: Any) -> None:
        super().__init__(**settings)
        self._arcs: dict[bytes, None] = {}  # distinct arcs, in the order first seen
        self._resolved: tuple[int, np.ndarray] | None = None

    @property
    def arc_count(self) -> int:
        """Distinct arcs kept for the consistent-labelling rule."""
        return len(self._arcs)

    def _apply(self, view: View, window: Window) -> int:
        # OR, sums, minima and a set of arcs: the views of a batch are applied as one.
        model = self.model
        cells = self.cones.cone_cells(view, window)
        measured = view.values[cells.reading, 3]
        hit = measured <= model.max_range
        at = np.where(hit, measured, 0.0)
        empty_end = np.where(hit, at - model.range_error, model.max_range)
        empty = (cells.delta <= empty_end) & (empty_end > model.min_range)
        arc = hit & (np.abs(cells.delta - at) <= model.range_error)
        layers = window.layers
        for mask, bit, count, nearest in ((empty, EMPTY, "seen_empty", "near_empty"),
                                          (arc, OCCUPIED, "seen_occupied", "near_occupied")):
            rows, cols = cells.row[mask], cells.col[mask]
            layers["label"][rows, cols] |= np.uint8(bit)
            np.add.at(layers[count], (rows, cols), np.uint32(1))
            np.minimum.at(layers[nearest], (rows, cols), cells.delta[mask].astype(np.float32))
        self._remember_arcs(cells.reading[arc], cells.col[arc] + window.ix0,
                            cells.row[arc] + window.iy0)
        return cells.dropped

    def _remember_arcs(self, owner: np.ndarray, ix: np.ndarray, iy: np.ndarray) -> None:
        """Keep each reading's arc once (standing still repeats the same arcs), as the
        bytes of its sorted cell keys: the key is the arc, and costs 8 bytes a cell."""
        if not owner.size:
            return
        keys = (ix.astype(np.int64) + _KEY_OFFSET) * _KEY_SHIFT + (iy + _KEY_OFFSET)
        order = np.lexsort((keys, owner))
        keys, owner = keys[order], owner[order]
        starts = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1]]).tolist()
        ends = starts[1:] + [owner.size]
        arcs = self._arcs
        for lo, hi in zip(starts, ends):
            arcs.setdefault(keys[lo:hi].tobytes())

    @applied_first
    def resolved_labels(self) -> np.ndarray:
        """The labels after the relabelling pass, over the map's bounds."""
        if self._resolved is None or self._resolved[0] != self.updates:
            layers = self._layers()
            ix0, iy0, ix1, _ = self.store.bounds()
            nx = ix1 - ix0
            keys = np.frombuffer(b"".join(self._arcs), dtype=np.int64)
            lengths = [len(arc) // 8 for arc in self._arcs]
            ix = keys // _KEY_SHIFT - _KEY_OFFSET
            iy = keys % _KEY_SHIFT - _KEY_OFFSET
            flat = ((iy - iy0) * nx + (ix - ix0)).astype(np.intp)
            owner = np.repeat(np.arange(len(lengths)), lengths)
            self._resolved = (self.updates, relabel_flat(
                layers["label"], layers["near_empty"], layers["near_occupied"], flat, owner))
        return self._resolved[1]

    @applied_first
    def raw_label_image(self) -> np.ndarray:
        """The labels as the lattice combined them, before relabelling."""
        return self._layers()["label"].copy()

    def _value(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return self.resolved_labels().copy()

    def _probability(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        resolved = self.resolved_labels()
        prob = np.full(resolved.shape, UNKNOWN_PROBABILITY)
        prob[resolved == EMPTY] = 0.0
        prob[resolved == OCCUPIED] = 1.0
        return prob

    def _known(self, layers: dict[str, np.ndarray]) -> np.ndarray:
        return self.resolved_labels() != UNKNOWN
