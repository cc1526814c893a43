"""The one interface every grid method offers, and the image type the maps hand out.

A method says which per-cell layers it keeps and how one view of readings changes them,
within a window of cells; this base class does the rest the same way for all of them:
validating readings, opening and committing the storage window, counting, and turning
the layers into whole-map images on demand (cached until the next update).
"""

from __future__ import annotations

import functools
import threading
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, Callable, ClassVar, Sequence, TypeVar

import numpy as np

from exmor.maps.cone import Cones, cones_for
from exmor.maps.model import Reading, SensorModel
from exmor.maps.storage import CellStore, LayerSpec, Window, make_store
from exmor.maps.view import BATCH_ENTRIES, View, checked

UNKNOWN_PROBABILITY = 0.5

_Read = TypeVar("_Read", bound=Callable[..., Any])


def applied_first(read: _Read) -> _Read:
    """A read of the map: the views kept are applied first, and the read is made under
    the map's lock, so that an update on another thread (the loop, while a window saves
    the map) waits for it and it never sees a map halfway through an update."""
    @functools.wraps(read)
    def reading(self: GridMap, *args: Any, **kwargs: Any) -> Any:
        with self._pending_lock:
            self._apply_pending()
            return read(self, *args, **kwargs)
    return reading  # type: ignore[return-value]


@dataclass(frozen=True)
class MapImage:
    """A whole map as an image: `prob[row, col]` is the cell whose lower-left corner is at
    (x0 + col*cell, y0 + row*cell) mm in the map frame; row 0 is the lowest y."""

    prob: np.ndarray  # float (ny, nx), occupancy probability, 0.5 = unknown
    x0: float  # mm
    y0: float  # mm
    cell: float  # mm

    @property
    def shape(self) -> tuple[int, int]:
        return self.prob.shape  # type: ignore[return-value]

    def centres(self) -> tuple[np.ndarray, np.ndarray]:
        """The x and y (mm) of every cell centre, each shaped like `prob`."""
        ny, nx = self.prob.shape
        xs = self.x0 + (np.arange(nx) + 0.5) * self.cell
        ys = self.y0 + (np.arange(ny) + 0.5) * self.cell
        return np.meshgrid(xs, ys)


class GridMap(ABC):
    """A grid map built from range readings, one view (all chosen sensors) per update."""

    method: ClassVar[str]
    layer_specs: ClassVar[tuple[LayerSpec, ...]]
    window_margin: ClassVar[int] = 0  # extra cells an update reads around its cones

    def __init__(self, *, storage: str = "dynamic", cell: float = 5.0,
                 extent: tuple[float, float, float, float] | None = None,
                 model: SensorModel = SensorModel()) -> None:
        if not isinstance(model, SensorModel):
            raise ValueError(f"model must be a SensorModel, got {model!r}")
        self.model = model
        self.store: CellStore = make_store(storage, self.layer_specs, cell, extent)
        self.cones: Cones = cones_for(model, self.store.cell)
        self.updates = 0  # views given
        self._dropped = 0  # cell updates that fell outside a static map
        self._pending: list[tuple[Reading, ...]] = []  # views given, not yet applied
        self._pending_readings = 0
        self._batch_readings = max(1, BATCH_ENTRIES // self.cones.length)
        # A read applies the views kept, so a reader on another thread (a save while the
        # loop runs) writes too: views are taken, applied and read under this lock.
        self._pending_lock = threading.RLock()
        self._cache: tuple[int, dict[str, np.ndarray]] | None = None

    @property
    def storage(self) -> str:
        return self.store.kind

    @property
    def cell(self) -> float:
        return self.store.cell

    @property
    @applied_first
    def dropped(self) -> int:
        """Cell updates that fell outside a static map."""
        return self._dropped

    def update(self, readings: Sequence[Reading]) -> None:
        """Add one view: one sample of every chosen sensor, taken at one pose.

        The readings are checked now; they are applied with the views after them, when
        the map is next read or a batch has gathered (`BATCH_ENTRIES`), in the order
        given, with the same result as one at a time."""
        readings = checked(readings)
        with self._pending_lock:
            self.updates += 1
            if readings:
                self._pending.append(readings)
                self._pending_readings += len(readings)
                if self._pending_readings >= self._batch_readings:
                    self._apply_pending()

    @applied_first
    def flush(self) -> None:
        """Apply the views given so far (every read does this first)."""

    def _apply_pending(self) -> None:
        if self._pending:
            views, self._pending, self._pending_readings = self._pending, [], 0
            self._apply_views(views)

    def __getstate__(self) -> dict[str, object]:  # a copy gets a lock of its own
        state = dict(self.__dict__)
        del state["_pending_lock"]
        return state

    def __setstate__(self, state: dict[str, object]) -> None:
        self.__dict__.update(state)
        self._pending_lock = threading.RLock()

    def _apply_views(self, views: list[tuple[Reading, ...]]) -> None:
        """Apply views in order: their readings' terms at once, then each group of them
        (see `View.split`) in the box of its windows."""
        for view in self.cones.view(views, self.window_margin).split():
            window = self.store.open(*view.bounds)
            self._dropped += self._apply(view, window)
            self.store.commit(window)

    @abstractmethod
    def _apply(self, view: View, window: Window) -> int:
        """Change the window's layers for the views of `view`, in their order, with the
        same result as one view at a time; return how many cell updates fell outside
        the window."""

    # --- whole-map views --------------------------------------------------------------

    @applied_first
    def layers(self) -> dict[str, np.ndarray]:
        """Every per-cell layer over the map's bounds (fresh copies)."""
        return {name: array.copy() for name, array in self._layers().items()}

    def _layers(self) -> dict[str, np.ndarray]:
        """The layers as of the views applied (a read calls this under `applied_first`)."""
        if self._cache is None or self._cache[0] != self.updates:
            self._cache = (self.updates, self._assemble())
        return self._cache[1]

    def _assemble(self) -> dict[str, np.ndarray]:
        """The layers over the map's bounds, as a method hands them out (by default as
        it stores them)."""
        return {name: self.store.assemble(name) for name in self.store.specs}

    def _image(self, prob: np.ndarray) -> MapImage:
        ix0, iy0, _, _ = self.store.bounds()
        return MapImage(prob, ix0 * self.cell, iy0 * self.cell, self.cell)

    @applied_first
    def probability_image(self) -> MapImage:
        """Occupancy probability of every cell (0.5 where unknown), for drawing and
        scoring."""
        return self._image(self._probability(self._layers()))

    @applied_first
    def known_mask(self) -> np.ndarray:
        """Which cells of `probability_image()` have been seen at all."""
        return self._known(self._layers())

    @applied_first
    def value_image(self) -> np.ndarray:
        """The method's own cell values on the same grid (see each method)."""
        return self._value(self._layers())

    @abstractmethod
    def _probability(self, layers: dict[str, np.ndarray]) -> np.ndarray: ...

    @abstractmethod
    def _known(self, layers: dict[str, np.ndarray]) -> np.ndarray: ...

    @abstractmethod
    def _value(self, layers: dict[str, np.ndarray]) -> np.ndarray: ...

    def __repr__(self) -> str:
        return (f"<{type(self).__name__} {self.method} {self.storage} {self.cell:g} mm "
                f"cells, {self.updates} updates, {self._dropped} dropped>")
