"""Where a map keeps its per-cell arrays: a fixed extent, or tiles allocated as it grows.

Every method stores named layers (e.g. Elfes' two evidence arrays) in one `CellStore`.
All stores share one lattice anchored at the map origin: cell (i, j) covers
[i*cell, (i+1)*cell) x [j*cell, (j+1)*cell) in mm. So a static map and a dynamic one put
the same reading into the same cells, and agree wherever both cover the plane.

A method never indexes the store directly. For each update it opens a `Window`, the small
rectangle of cells the update can touch, works on the window's dense arrays with numpy, and
commits it. The window's size depends on the sensor's reach, not on the map's size, which
is what keeps the cost of one update independent of how large the map has grown.
"""

from __future__ import annotations

import math
import numbers
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Sequence

import numpy as np

STORAGES: tuple[str, ...] = ("static", "dynamic")

STATIC_BUDGET_BYTES = 64 * 2**20
"""Most memory a static map's layers may take (64 MiB: 4.2 million cells for Elfes' two
float64 layers, 10 m x 10 m at 5 mm). Drawing and scoring a map make a few whole-map
arrays more, so a run's peak is some times this; beyond it, dynamic storage (which grows
only where the robot goes) or bigger cells are the answer."""


class StaticMapTooLarge(ValueError):
    """A static extent whose layers would not fit `STATIC_BUDGET_BYTES`."""

DEFAULT_TILE_CELLS = 128
"""Side of a dynamic tile in cells (640 mm at 5 mm cells). Large enough that most update
windows (about 40 cells wide) fall inside one tile and need no copy."""


@dataclass(frozen=True)
class LayerSpec:
    """One per-cell array of a method: its name, type and the value of an untouched cell."""

    name: str
    dtype: type | np.dtype
    fill: float = 0


@dataclass
class Window:
    """A rectangle of cells, [iy0, iy0+ny) x [ix0, ix0+nx), as dense arrays (row = y).

    The arrays are views into the store when it can give them, copies otherwise; either
    way `CellStore.commit` makes the changes stick. `parents` are the contiguous arrays
    the views are cut from (a tile, a static extent; the copies themselves for a copied
    window), with the window's first cell at (row, col) `origin` in them: a method may
    index a parent by flat index, cheaper than a 2-D view, but must change no cell of it
    outside the window.
    """

    ix0: int
    iy0: int
    nx: int
    ny: int
    layers: dict[str, np.ndarray]
    copied: bool = False
    clipped: bool = False  # the store cut the window asked for (edge of a static map)
    parents: dict[str, np.ndarray] | None = None
    origin: tuple[int, int] = (0, 0)

    def __post_init__(self) -> None:
        if self.parents is None:
            self.parents = self.layers

    @property
    def stride(self) -> int:
        """Cells per row of the parents."""
        return next(iter(self.parents.values())).shape[1]  # type: ignore[union-attr]

    def flat_parent(self, name: str) -> np.ndarray:
        """Layer `name`'s parent as one flat array: a view, so that what is written to it
        sticks (a parent that is not contiguous would be copied instead: refused)."""
        parent = self.parents[name]  # type: ignore[index]
        if not parent.flags.c_contiguous:
            raise ValueError(f"the parent of layer {name!r} is not contiguous")
        return parent.reshape(-1)

    def parent_corner(self) -> tuple[int, int]:
        """The lattice cell (ix, iy) at the parents' cell (0, 0)."""
        return self.ix0 - self.origin[1], self.iy0 - self.origin[0]

    def contains(self, ix: np.ndarray, iy: np.ndarray) -> np.ndarray:
        """Which of these global cells lie in the window."""
        return ((ix >= self.ix0) & (ix < self.ix0 + self.nx)
                & (iy >= self.iy0) & (iy < self.iy0 + self.ny))


class CellStore(ABC):
    """Named per-cell layers on the shared lattice."""

    kind: str

    def __init__(self, layers: Sequence[LayerSpec], cell: float) -> None:
        if isinstance(cell, bool) or not isinstance(cell, numbers.Real) \
                or not (math.isfinite(cell) and cell > 0):
            raise ValueError(f"the cell size must be a positive number of mm, got {cell!r}")
        names = [spec.name for spec in layers]
        if len(set(names)) != len(names) or not names:
            raise ValueError(f"a store needs distinct layer names, got {names}")
        self.cell = float(cell)
        self.specs: dict[str, LayerSpec] = {spec.name: spec for spec in layers}

    def cell_of(self, x: float) -> int:
        """The lattice index of the cell holding coordinate x (mm)."""
        return math.floor(x / self.cell)

    @abstractmethod
    def open(self, ix0: int, iy0: int, ix1: int, iy1: int) -> Window:
        """A window on the cells [ix0, ix1) x [iy0, iy1), cut to what the store holds."""

    @abstractmethod
    def commit(self, window: Window) -> None:
        """Write a window's changes back."""

    @abstractmethod
    def bounds(self) -> tuple[int, int, int, int]:
        """(ix0, iy0, ix1, iy1), half-open, of the cells the store spans: the whole
        extent of a static map, what updates touched of a dynamic one (at least the
        origin's cell)."""

    @abstractmethod
    def assemble(self, name: str) -> np.ndarray:
        """One layer over `bounds()` as a dense (ny, nx) array (a copy)."""

    def _blank(self, name: str, ny: int, nx: int) -> np.ndarray:
        spec = self.specs[name]
        return np.full((ny, nx), spec.fill, dtype=spec.dtype)


class StaticStore(CellStore):
    """A fixed extent, decided up front; cells outside it are not stored."""

    kind = "static"

    def __init__(self, layers: Sequence[LayerSpec], cell: float,
                 extent: tuple[float, float, float, float]) -> None:
        super().__init__(layers, cell)
        try:
            x_min, y_min, x_max, y_max = (float(v) for v in extent)
        except (TypeError, ValueError):
            raise ValueError("a static extent is (x_min, y_min, x_max, y_max) in mm, "
                             f"got {extent!r}") from None
        if not all(math.isfinite(v) for v in (x_min, y_min, x_max, y_max)) \
                or not (x_max > x_min and y_max > y_min):
            raise ValueError("a static extent needs finite x_min < x_max and y_min < y_max "
                             f"(mm), got {extent!r}")
        self.extent = (x_min, y_min, x_max, y_max)
        # Snapped outwards to the lattice, so that a cell partly inside is kept.
        self.ix0, self.iy0 = self.cell_of(x_min), self.cell_of(y_min)
        self.ix1 = max(self.ix0 + 1, math.ceil(x_max / self.cell))
        self.iy1 = max(self.iy0 + 1, math.ceil(y_max / self.cell))
        nx, ny = self.ix1 - self.ix0, self.iy1 - self.iy0
        need = static_bytes(layers, self.cell, self.extent)
        if need > STATIC_BUDGET_BYTES:
            raise StaticMapTooLarge(
                f"static map storage of {nx} x {ny} cells of {self.cell:g} mm would need "
                f"{_mib(need)} for its layers, over the budget of {_mib(STATIC_BUDGET_BYTES)}"
                f"; choose dynamic storage (it grows only where the robot goes) or cells of "
                f"at least {_cell_that_fits(layers, self.cell, self.extent):g} mm")
        self.arrays = {name: self._blank(name, ny, nx) for name in self.specs}

    def open(self, ix0: int, iy0: int, ix1: int, iy1: int) -> Window:
        asked = (ix0, iy0, ix1, iy1)
        ix0, iy0 = max(ix0, self.ix0), max(iy0, self.iy0)
        ix1, iy1 = max(ix0, min(ix1, self.ix1)), max(iy0, min(iy1, self.iy1))
        cols = slice(ix0 - self.ix0, ix1 - self.ix0)
        rows = slice(iy0 - self.iy0, iy1 - self.iy0)
        views = {name: array[rows, cols] for name, array in self.arrays.items()}
        return Window(ix0, iy0, ix1 - ix0, iy1 - iy0, views,
                      clipped=(ix0, iy0, ix1, iy1) != asked, parents=self.arrays,
                      origin=(rows.start, cols.start))

    def commit(self, window: Window) -> None:
        """Nothing to do: the window's arrays are views into the extent."""

    def bounds(self) -> tuple[int, int, int, int]:
        return self.ix0, self.iy0, self.ix1, self.iy1

    def assemble(self, name: str) -> np.ndarray:
        return self.arrays[name].copy()


def static_bytes(layers: Sequence[LayerSpec], cell: float,
                 extent: tuple[float, float, float, float]) -> int:
    """The bytes the layers of a static map over `extent` (mm, snapped outwards) take."""
    x_min, y_min, x_max, y_max = extent
    nx = max(1, math.ceil(x_max / cell) - math.floor(x_min / cell))
    ny = max(1, math.ceil(y_max / cell) - math.floor(y_min / cell))
    return nx * ny * sum(np.dtype(spec.dtype).itemsize for spec in layers)


def _cell_that_fits(layers: Sequence[LayerSpec], cell: float,
                    extent: tuple[float, float, float, float]) -> float:
    """The smallest cell (in half millimetres) whose static map fits the budget."""
    need = static_bytes(layers, cell, extent)
    bigger = math.ceil(2 * cell * math.sqrt(need / STATIC_BUDGET_BYTES)) / 2
    while static_bytes(layers, bigger, extent) > STATIC_BUDGET_BYTES:
        bigger += 0.5
    return bigger


def _mib(size: int) -> str:
    return f"{size / 2**20:.0f} MiB" if size >= 2**20 else f"{size / 2**20:.2f} MiB"


class DynamicStore(CellStore):
    """Square tiles of `tile` x `tile` cells in a dict, allocated when first touched.

    A window inside one tile is a view (no copy); one that straddles tiles is copied in
    and out, which costs its own size, never the map's.

    Finding a tile is one dict look-up whatever the number of tiles, and no update ever
    copies more than its own window, so a 10 m map updates as fast as a 0.5 m one.
    """

    kind = "dynamic"

    def __init__(self, layers: Sequence[LayerSpec], cell: float,
                 tile: int = DEFAULT_TILE_CELLS) -> None:
        super().__init__(layers, cell)
        if isinstance(tile, bool) or not isinstance(tile, int) or tile < 4:
            raise ValueError(f"a tile is an int of at least 4 cells, got {tile!r}")
        self.tile = tile
        # Tiles are centred on the origin, where the robot starts: its first windows
        # then fall inside one tile instead of straddling four.
        self.shift = tile // 2
        self.tiles: dict[tuple[int, int], dict[str, np.ndarray]] = {}
        self._bounds: tuple[int, int, int, int] | None = None

    def _tile(self, key: tuple[int, int]) -> dict[str, np.ndarray]:
        found = self.tiles.get(key)
        if found is None:
            found = {name: self._blank(name, self.tile, self.tile) for name in self.specs}
            self.tiles[key] = found
        return found

    def _grow_bounds(self, ix0: int, iy0: int, ix1: int, iy1: int) -> None:
        b = self._bounds
        self._bounds = (ix0, iy0, ix1, iy1) if b is None else (
            min(b[0], ix0), min(b[1], iy0), max(b[2], ix1), max(b[3], iy1))

    def _key(self, i: int) -> int:
        """The tile index along one axis of lattice cell i."""
        return (i + self.shift) // self.tile

    def _start(self, key: int) -> int:
        """The first lattice cell of tile `key` along one axis."""
        return key * self.tile - self.shift

    def reserve(self, ix0: int, iy0: int, ix1: int, iy1: int) -> None:
        """Allocate the tiles over [ix0, ix1) x [iy0, iy1) now (a known arena, or a
        benchmark of a large map)."""
        for ty in range(self._key(iy0), self._key(iy1 - 1) + 1):
            for tx in range(self._key(ix0), self._key(ix1 - 1) + 1):
                self._tile((tx, ty))
        self._grow_bounds(ix0, iy0, ix1, iy1)

    def open(self, ix0: int, iy0: int, ix1: int, iy1: int) -> Window:
        ix1, iy1 = max(ix0, ix1), max(iy0, iy1)
        tx0, ty0 = self._key(ix0), self._key(iy0)
        if ix1 - ix0 and iy1 - iy0 and self._key(ix1 - 1) == tx0 and self._key(iy1 - 1) == ty0:
            # Within one tile (the common case): views, nothing to copy.
            tile = self._tile((tx0, ty0))
            x_start, y_start = self._start(tx0), self._start(ty0)
            rows = slice(iy0 - y_start, iy1 - y_start)
            cols = slice(ix0 - x_start, ix1 - x_start)
            views = {name: array[rows, cols] for name, array in tile.items()}
            return Window(ix0, iy0, ix1 - ix0, iy1 - iy0, views, parents=tile,
                          origin=(rows.start, cols.start))
        window = Window(ix0, iy0, ix1 - ix0, iy1 - iy0,
                        {name: self._blank(name, iy1 - iy0, ix1 - ix0) for name in self.specs},
                        copied=True)
        for _, tile, win_part, tile_part in self._overlaps(window, allocate=False):
            for name, array in tile.items():
                window.layers[name][win_part] = array[tile_part]
        return window

    def commit(self, window: Window) -> None:
        if window.nx == 0 or window.ny == 0:
            return
        if window.copied:
            for _, tile, win_part, tile_part in self._overlaps(window, allocate=True):
                for name, array in tile.items():
                    array[tile_part] = window.layers[name][win_part]
        self._grow_bounds(window.ix0, window.iy0, window.ix0 + window.nx,
                          window.iy0 + window.ny)

    def _overlaps(self, window: Window, *, allocate: bool):
        """Each tile meeting the window, with the matching slices of both (a missing tile
        is skipped when reading, allocated when writing)."""
        ix1, iy1 = window.ix0 + window.nx, window.iy0 + window.ny
        for ty in range(self._key(window.iy0), self._key(iy1 - 1) + 1):
            for tx in range(self._key(window.ix0), self._key(ix1 - 1) + 1):
                key = (tx, ty)
                tile = self._tile(key) if allocate else self.tiles.get(key)
                if tile is None:
                    continue
                x_start, y_start = self._start(tx), self._start(ty)
                x_lo, x_hi = max(window.ix0, x_start), min(ix1, x_start + self.tile)
                y_lo, y_hi = max(window.iy0, y_start), min(iy1, y_start + self.tile)
                win_part = (slice(y_lo - window.iy0, y_hi - window.iy0),
                            slice(x_lo - window.ix0, x_hi - window.ix0))
                tile_part = (slice(y_lo - y_start, y_hi - y_start),
                             slice(x_lo - x_start, x_hi - x_start))
                yield key, tile, win_part, tile_part

    def bounds(self) -> tuple[int, int, int, int]:
        return self._bounds if self._bounds is not None else (0, 0, 1, 1)

    def assemble(self, name: str) -> np.ndarray:
        ix0, iy0, ix1, iy1 = self.bounds()
        whole = Window(ix0, iy0, ix1 - ix0, iy1 - iy0,
                       {name: self._blank(name, iy1 - iy0, ix1 - ix0)}, copied=True)
        for _, tile, win_part, tile_part in self._overlaps(whole, allocate=False):
            whole.layers[name][win_part] = tile[name][tile_part]
        return whole.layers[name]


def make_store(storage: str, layers: Sequence[LayerSpec], cell: float,
               extent: tuple[float, float, float, float] | None = None) -> CellStore:
    """The store named `storage`: "static" needs an extent, "dynamic" grows by itself."""
    if storage == "static":
        if extent is None:
            raise ValueError("static storage needs an extent (x_min, y_min, x_max, y_max) "
                             "in mm")
        return StaticStore(layers, cell, extent)
    if storage == "dynamic":
        if extent is not None:
            raise ValueError("dynamic storage grows as the robot travels: give an extent "
                             "only with storage='static'")
        return DynamicStore(layers, cell)
    raise ValueError(f"unknown map storage {storage!r}; choose one of {', '.join(STORAGES)}")
