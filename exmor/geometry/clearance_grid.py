"""A lower bound on a scene's clearance anywhere, read from a grid filled block by block.

A robot crossing open floor asks "is anything near?" at every tick, for its sensors (can
any ray reach a surface?) and for its body (may it move unchecked?). Asking the scene costs
a clearance query against every shape; the answer hardly changes from one tick to the next.
The grid keeps the clearance at the centres of square cells: for a point within a cell,
that value less half the cell's diagonal is a lower bound (clearance changes no faster than
the point moves). Blocks of cells are computed the first time a point falls in them, so a
run pays only for the floor it covers, and every robot in the same scene shares them.
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from exmor.geometry.scene import Scene

CELL_MM = 10.0
"""Grid spacing: the bound is at most half a diagonal (7.1 mm) below the true clearance."""

_BLOCK_CELLS = 16
"""Cells per side of a block computed in one query (256 points at once)."""

_GRIDS: weakref.WeakKeyDictionary[Scene, ClearanceGrid] = weakref.WeakKeyDictionary()


class ClearanceGrid:
    """`floor(x, y)`: a lower bound on `scene.clearance(x, y)` (0 where it is not positive)."""

    def __init__(self, scene: Scene, cell: float = CELL_MM) -> None:
        self.scene = scene
        self.cell = float(cell)
        # half the diagonal, and a hair for the rounding of the clearance itself
        self._slack = self.cell * math.sqrt(0.5) + 1e-6
        self._blocks: dict[tuple[int, int], list[list[float]]] = {}

    def floor(self, x: float, y: float) -> float:
        i, j = math.floor(x / self.cell), math.floor(y / self.cell)
        key = (i // _BLOCK_CELLS, j // _BLOCK_CELLS)
        block = self._blocks.get(key)
        if block is None:
            block = self._blocks[key] = self._fill(*key)
        return block[i % _BLOCK_CELLS][j % _BLOCK_CELLS]

    def _fill(self, bi: int, bj: int) -> list[list[float]]:
        n, cell = _BLOCK_CELLS, self.cell
        centres = (np.arange(n) + 0.5) * cell
        xs = np.repeat(bi * n * cell + centres, n)
        ys = np.tile(bj * n * cell + centres, n)
        clearance, _ = self.scene.clearance(xs, ys)
        return np.maximum(clearance - self._slack, 0.0).reshape(n, n).tolist()


def clearance_grid(scene: Scene) -> ClearanceGrid:
    """The scene's grid, made on first use and kept while the scene lives."""
    grid = _GRIDS.get(scene)
    if grid is None:
        grid = _GRIDS[scene] = ClearanceGrid(scene)
    return grid
