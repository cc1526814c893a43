"""The cells a straight segment passes on a unit grid: the geometry behind
`SectorGrid.sectors_on_path` (no sectors, no states here)."""

from __future__ import annotations

import math

Cell = tuple[int, int]


def clip(a: tuple[float, float], b: tuple[float, float], columns: int,
          rows: int) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """Liang-Barsky: the part of segment a-b (in sector units) inside [0, columns] x [0, rows],
    or None; keeps the walk short when a point lies far off the grid."""
    t0, t1 = 0.0, 1.0
    dx, dy = b[0] - a[0], b[1] - a[1]
    for p, q in ((-dx, a[0]), (dx, columns - a[0]), (-dy, a[1]), (dy, rows - a[1])):
        if p == 0:
            if q < 0:
                return None
        elif p < 0:
            t0 = max(t0, q / p)
        else:
            t1 = min(t1, q / p)
    if t0 > t1:
        return None
    # unclipped ends stay exact: a + 1*(b - a) may miss b by an ulp, across a sector edge
    return (a if t0 == 0 else (a[0] + t0 * dx, a[1] + t0 * dy),
            b if t1 == 1 else (a[0] + t1 * dx, a[1] + t1 * dy))


def walk(a: tuple[float, float], b: tuple[float, float]) -> list[Cell]:
    """The cells (sector units, unbounded) from a's to b's, one 4-neighbour step at a time
    (Amanatides-Woo). The step count is fixed by the end cells, so rounding can never make
    the walk miss b's cell; on a tie (an exact corner) x steps first."""
    (i, j), (i1, j1) = (math.floor(a[0]), math.floor(a[1])), (math.floor(b[0]), math.floor(b[1]))
    dx, dy = b[0] - a[0], b[1] - a[1]
    si, sj = (1 if i1 > i else -1), (1 if j1 > j else -1)

    def first_edge(start: float, cell: int, step: int, delta: float) -> float:
        edge = cell + 1 if step > 0 else cell
        return (edge - start) / delta if delta else math.inf

    tx, ty = first_edge(a[0], i, si, dx), first_edge(a[1], j, sj, dy)
    ddx, ddy = (abs(1 / dx) if dx else math.inf), (abs(1 / dy) if dy else math.inf)
    left_i, left_j = abs(i1 - i), abs(j1 - j)
    cells = [(i, j)]
    while left_i or left_j:
        if left_i and (not left_j or tx <= ty):
            i, tx, left_i = i + si, tx + ddx, left_i - 1
        else:
            j, ty, left_j = j + sj, ty + ddy, left_j - 1
        cells.append((i, j))
    return cells

