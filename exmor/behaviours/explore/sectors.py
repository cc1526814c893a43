"""Virtual sectors: the bookkeeping behind the paper's exploration of an unknown closed room.

The room is cut into square sectors of side `size` mm; sector (i, j) = (column, row) covers
x in [x0 + i*size, x0 + (i+1)*size) and y in [y0 + j*size, y0 + (j+1)*size). The paper's
steps and where they live here (the robot's own moves, steps 1, 2, 7 and 8, belong to the
exploration level; this module only keeps the marks):

    2      the sectors of the travelled wall path ......... SectorGrid.sectors_on_path
    3, 4   maximal extension, the array of that size ...... SectorGrid.covering
    5      the wall path's sectors become "obstacle" ...... SectorGrid.mark
    6      outer unmarked sectors become "unreachable" .... SectorGrid.mark_outside_unreachable
    7      the next unmarked sector, then "free" .......... SectorGrid.path_to_nearest_unmarked,
                                                            SectorGrid.set_state
    9-13   enclosing an obstacle gone round (step 8) ...... SectorGrid.enclose_obstacle, made of
           9 obstacle_box, 10 mark_loop_temporary, 11 mark_outside_temporary,
           12 mark_enclosed_unreachable, 13 clear_temporary
    stop   all sectors marked ............................. SectorGrid.complete; sectors no path
                                                            reaches: mark_unreachable_from

"Temporary" is a mark beside the state, as in the paper, and lives only within step 9-13.
No robot, Qt or I/O here: stdlib and numpy only. The states and the frozen picture are in
`sector_picture`, the cells a segment passes in `cell_walk`.
"""

from __future__ import annotations

import heapq
import math
from collections import deque
from collections.abc import Callable, Iterable

import numpy as np

from exmor.behaviours.explore.cell_walk import clip, walk
from exmor.behaviours.explore.sector_picture import (LETTERS, Sector, SectorPicture, SectorState,
                                                    count_states)

__all__ = ["LETTERS", "Box", "Sector", "SectorGrid", "SectorPicture", "SectorState"]

Box = tuple[int, int, int, int]  # i_min, j_min, i_max, j_max, inclusive

_STATES = tuple(SectorState)
_CODE = {state: code for code, state in enumerate(_STATES)}
_NEIGHBOURS = ((1, 0), (0, 1), (-1, 0), (0, -1))  # +x, +y, -x, -y: the search order


class SectorGrid:
    """The paper's array of virtual sectors: a state per sector and the temporary marks."""

    def __init__(self, x0: float, y0: float, size: float, columns: int, rows: int) -> None:
        if not all(math.isfinite(v) for v in (x0, y0, size)) or size <= 0:
            raise ValueError(f"need finite x0, y0 and size > 0, got {x0!r}, {y0!r}, {size!r}")
        if int(columns) != columns or int(rows) != rows or columns < 1 or rows < 1:
            raise ValueError(f"need whole columns and rows >= 1, got {columns!r}, {rows!r}")
        self._x0, self._y0, self._size = float(x0), float(y0), float(size)
        self._columns, self._rows = int(columns), int(rows)
        self._codes = np.full((self._rows, self._columns), _CODE[SectorState.UNMARKED], np.int8)
        self._temporary: set[Sector] = set()
        self._blocked: set[frozenset[Sector]] = set()  # steps no plan takes (block_step)
        self.version = 0  # grows whenever a state or a temporary mark changes

    @classmethod
    def covering(cls, points: Iterable[tuple[float, float]], size: float) -> SectorGrid:
        """Steps 3-4: the smallest grid holding every point of the travelled path."""
        xs, ys = [], []
        for x, y in points:
            if not (math.isfinite(x) and math.isfinite(y)):
                raise ValueError(f"a point is not finite: {(x, y)!r}")
            xs.append(float(x))
            ys.append(float(y))
        if not xs:
            raise ValueError("covering needs at least one point")
        if not (math.isfinite(size) and size > 0):
            raise ValueError(f"need a finite size > 0, got {size!r}")
        # floor + 1, not ceil: a far point exactly on a sector edge needs one sector more
        x0, y0 = min(xs), min(ys)
        return cls(x0, y0, size, math.floor((max(xs) - x0) / size) + 1,
                   math.floor((max(ys) - y0) / size) + 1)

    @property
    def x0(self) -> float:
        """Left edge of column 0 (mm)."""
        return self._x0

    @property
    def y0(self) -> float:
        """Bottom edge of row 0 (mm)."""
        return self._y0

    @property
    def size(self) -> float:
        """Side of a sector (mm)."""
        return self._size

    @property
    def columns(self) -> int:
        """Sectors along x."""
        return self._columns

    @property
    def rows(self) -> int:
        """Sectors along y."""
        return self._rows

    def sector_of(self, x: float, y: float) -> Sector | None:
        """The sector under a point, or None off the grid (the robot left the known room)."""
        if not (math.isfinite(x) and math.isfinite(y)):
            return None
        cell = (math.floor((x - self._x0) / self._size), math.floor((y - self._y0) / self._size))
        return cell if self.contains(cell) else None

    def _check(self, sector: Sector) -> Sector:
        if not self.contains(sector):
            raise ValueError(f"sector {sector!r} is outside the {self._columns}x{self._rows} grid")
        return int(sector[0]), int(sector[1])

    def centre(self, sector: Sector) -> tuple[float, float]:
        """The point the robot steers to when it heads for a sector."""
        i, j = self._check(sector)
        return self._x0 + (i + 0.5) * self._size, self._y0 + (j + 0.5) * self._size

    def contains(self, sector: Sector) -> bool:
        """Whether a sector index lies on the grid."""
        i, j = sector
        return 0 <= i < self._columns and 0 <= j < self._rows

    def state(self, sector: Sector) -> SectorState:
        """What is known of a sector."""
        i, j = self._check(sector)
        return _STATES[self._codes[j, i]]

    def set_state(self, sector: Sector, state: SectorState) -> None:
        """Record what was learnt of one sector (step 7 marks a reached sector free)."""
        i, j = self._check(sector)
        code = _CODE[SectorState(state)]
        if self._codes[j, i] != code:
            self._codes[j, i] = code
            self.version += 1

    def mark(self, sectors: Iterable[Sector], state: SectorState) -> None:
        """Give many sectors one state (step 5: the wall path becomes obstacle)."""
        for sector in sectors:
            self.set_state(sector, state)

    def is_temporary(self, sector: Sector) -> bool:
        """Whether a sector carries the temporary mark of steps 10-11."""
        return self._check(sector) in self._temporary

    def passable(self, sector: Sector) -> bool:
        """Whether the robot may plan through a sector: free, or not yet known."""
        return self.state(sector) in (SectorState.FREE, SectorState.UNMARKED)

    def block_step(self, a: Sector, b: Sector) -> None:
        """The robot could not get from sector `a` into its neighbour `b`: something the
        sectors do not show lies between them (a thin wall jutting out, whose sectors the
        planner crossed at a wall cost, while the way round its tip costs the same). No
        plan takes that step again, either way; the marks stay as they are."""
        a, b = self._check(a), self._check(b)
        if abs(a[0] - b[0]) + abs(a[1] - b[1]) != 1:
            raise ValueError(f"sectors {a} and {b} are not neighbours")
        self._blocked.add(frozenset((a, b)))
        self.version += 1

    def unblock_steps(self) -> int:
        """Open every blocked step again (how many there were)."""
        count = len(self._blocked)
        if count:
            self._blocked.clear()
            self.version += 1
        return count

    def step_blocked(self, a: Sector, b: Sector) -> bool:
        """Whether `block_step` closed the step between `a` and `b`."""
        return frozenset((a, b)) in self._blocked

    def _flood(self, seeds: Iterable[Sector], allowed: Callable[[Sector], bool],
               planning: bool = False) -> dict[Sector, Sector | None]:
        """Breadth-first from seeds through sectors `allowed` says yes to; seeds are always in.
        Maps each reached sector to the one it was reached from (None for seeds). A plan
        (`planning`) takes no blocked step; the marks of steps 6 and 9-13 ignore them."""
        came: dict[Sector, Sector | None] = {}
        queue: deque[Sector] = deque()
        for seed in seeds:
            if seed not in came:
                came[seed] = None
                queue.append(seed)
        while queue:
            here = queue.popleft()
            for n in ((here[0] + di, here[1] + dj) for di, dj in _NEIGHBOURS):
                if n not in came and self.contains(n) and allowed(n) \
                        and not (planning and self.step_blocked(here, n)):
                    came[n] = here
                    queue.append(n)
        return came

    def _border(self, box: Box) -> list[Sector]:
        i0, j0, i1, j1 = box
        return [(i, j) for j in range(j0, j1 + 1) for i in range(i0, i1 + 1)
                if i in (i0, i1) or j in (j0, j1)]

    def sectors_on_path(self, points: Iterable[tuple[float, float]], *,
                        clamp: bool = False) -> list[Sector]:
        """Step 2: the sectors a polyline passes, in order and 4-connected (every sector a
        segment touches, not only those of its points), so a ring of them has no gap, not even
        a diagonal one, a flood fill could leak through. Where a segment crosses exactly
        through a sector corner, the sector beside it along x is taken first. Parts off the
        grid are skipped, or with `clamp` moved onto its edge sectors, so that a ring round an
        obstacle whose odometry drifted beyond the outer wall's path stays closed; a sector
        may come again later (a loop), never twice in a row."""
        path: list[Sector] = []
        top_x, top_y = math.nextafter(self._columns, 0), math.nextafter(self._rows, 0)

        def add(cell: Sector) -> None:
            if self.contains(cell) and (not path or path[-1] != cell):
                path.append(cell)

        previous = None
        for x, y in points:
            if not (math.isfinite(x) and math.isfinite(y)):
                continue
            point = ((x - self._x0) / self._size, (y - self._y0) / self._size)
            if clamp:
                point = (min(max(point[0], 0.0), top_x), min(max(point[1], 0.0), top_y))
            if previous is None:
                add((math.floor(point[0]), math.floor(point[1])))
            else:
                clipped = clip(previous, point, self._columns, self._rows)
                for cell in walk(*clipped) if clipped is not None else ():
                    add(cell)
            previous = point
        return path

    def mark_outside_unreachable(self) -> set[Sector]:
        """Step 6: unmarked sectors joined to the grid's edge lie outside the wall ring."""
        unmarked = lambda s: self.state(s) is SectorState.UNMARKED  # noqa: E731
        seeds = [s for s in self._border((0, 0, self._columns - 1, self._rows - 1)) if unmarked(s)]
        reached = set(self._flood(seeds, unmarked))
        self.mark(reached, SectorState.UNREACHABLE)
        return reached

    def obstacle_box(self, loop: Iterable[Sector]) -> Box:
        """Step 9: the loop's extension grown by one sector each side (so the outside of the
        loop surrounds it), clipped to the grid; (i_min, j_min, i_max, j_max) inclusive."""
        cells = [self._check(s) for s in loop]
        if not cells:
            raise ValueError("an obstacle loop needs at least one sector")
        i0, i1 = min(c[0] for c in cells), max(c[0] for c in cells)
        j0, j1 = min(c[1] for c in cells), max(c[1] for c in cells)
        return (max(0, i0 - 1), max(0, j0 - 1),
                min(self._columns - 1, i1 + 1), min(self._rows - 1, j1 + 1))

    def mark_loop_temporary(self, loop: Iterable[Sector]) -> set[Sector]:
        """Step 10: the sectors driven round the obstacle are obstacle, and temporary."""
        cells = {self._check(s) for s in loop}
        self.mark(cells, SectorState.OBSTACLE)
        self._temporary |= cells
        self.version += 1
        return cells

    def mark_outside_temporary(self, loop: Iterable[Sector], box: Box) -> set[Sector]:
        """Step 11: what the box's edge reaches without crossing the loop lies outside it."""
        ring = {self._check(s) for s in loop}
        seeds = [s for s in self._border(box) if s not in ring]
        outside = set(self._flood(seeds, lambda s: s not in ring
                                  and box[0] <= s[0] <= box[2] and box[1] <= s[1] <= box[3]))
        self._temporary |= outside
        self.version += 1
        return outside

    def mark_enclosed_unreachable(self, box: Box) -> set[Sector]:
        """Step 12: unmarked sectors of the box left without a temporary mark are enclosed by
        the loop: inside the obstacle, never to be visited. Known states are kept."""
        box_sectors = ((i, j) for j in range(box[1], box[3] + 1) for i in range(box[0], box[2] + 1))
        enclosed = {s for s in box_sectors if s not in self._temporary
                    and self.state(s) is SectorState.UNMARKED}
        self.mark(enclosed, SectorState.UNREACHABLE)
        return enclosed

    def clear_temporary(self) -> None:
        """Step 13: the temporary marks only served steps 10-12."""
        if self._temporary:
            self._temporary.clear()
            self.version += 1

    def enclose_obstacle(self, loop: Iterable[Sector]) -> dict[str, set[Sector]]:
        """Steps 9-13 for the sectors visited going round an obstacle (step 8): the loop
        becomes obstacle, what it encloses unreachable. An empty loop changes nothing."""
        cells = list(loop)
        if not cells:
            return {"obstacle": set(), "unreachable": set()}
        box = self.obstacle_box(cells)
        obstacle = self.mark_loop_temporary(cells)
        self.mark_outside_temporary(cells, box)
        unreachable = self.mark_enclosed_unreachable(box)
        self.clear_temporary()
        return {"obstacle": obstacle, "unreachable": unreachable}

    def path_to_nearest_unmarked(self, start: Sector) -> list[Sector] | None:
        """Step 7: the shortest 4-connected way through passable sectors to the nearest
        unmarked one, start..target inclusive; None when none can be reached. The start may
        be in any state (the robot may stand in an obstacle sector beside a wall); an unmarked
        start is its own target."""
        came = self._flood([self._check(start)], self.passable, planning=True)  # breadth-first
        target = next((s for s in came if self.state(s) is SectorState.UNMARKED), None)
        if target is None:
            return None
        path = [target]
        while (step := came[path[-1]]) is not None:
            path.append(step)
        return path[::-1]

    def unmarked_regions(self, min_region: int = 1) -> set[Sector]:
        """The passable sectors of every region (4-connected through passable sectors) that
        holds an unmarked sector and has at least `min_region` sectors."""
        regions: set[Sector] = set()
        seen: set[Sector] = set()
        for seed in ((i, j) for j in range(self._rows) for i in range(self._columns)):
            if seed in seen or self.state(seed) is not SectorState.UNMARKED:
                continue
            region = set(self._flood([seed], self.passable))
            seen |= region
            if len(region) >= min_region:
                regions |= region
        return regions

    def path_through_walls(self, start: Sector, wall_cost: float = 8.0,
                           min_region: int = 3) -> list[Sector] | None:
        """Step 7 when no passable way is left: the cheapest way to the nearest unmarked
        sector that may also cross *obstacle* sectors, at `wall_cost` each (never
        unreachable ones). Obstacle sectors are those the robot drove through along a wall;
        where the room's walls run askew to the grid (the start heading is anyone's), their
        staircases can cut a free region off from the rest though the robot fits through.
        Only regions of at least `min_region` unmarked sectors count: a lone one among wall
        sectors is a corner of the staircase, not a region. None when no such sector is
        left in reach even so."""
        start = self._check(start)
        unmarked = lambda s: self.state(s) is SectorState.UNMARKED  # noqa: E731
        small: set[Sector] = set()
        best = {start: 0.0}
        came: dict[Sector, Sector | None] = {start: None}
        queue = [(0.0, start)]
        while queue:
            cost, here = heapq.heappop(queue)
            if cost > best[here]:
                continue
            if here != start and unmarked(here) and here not in small:
                region = set(self._flood([here], unmarked))
                if len(region) >= min_region:
                    path = [here]
                    while (step := came[path[-1]]) is not None:
                        path.append(step)
                    return path[::-1]
                small |= region  # too small to be a region: only a way through
            for n in ((here[0] + di, here[1] + dj) for di, dj in _NEIGHBOURS):
                if not self.contains(n) or self.state(n) is SectorState.UNREACHABLE \
                        or self.step_blocked(here, n):
                    continue
                step = wall_cost if self.state(n) is SectorState.OBSTACLE else 1.0
                if cost + step < best.get(n, math.inf):
                    best[n] = cost + step
                    came[n] = here
                    heapq.heappush(queue, (cost + step, n))
        return None

    def mark_unreachable_from(self, start: Sector) -> set[Sector]:
        """Unmarked sectors no passable way from `start` reaches are unreachable, so the
        exploration can end with every sector marked."""
        reached = self._flood([self._check(start)], self.passable, planning=True)
        lost = {(i, j) for j in range(self._rows) for i in range(self._columns)
                if (i, j) not in reached and self.state((i, j)) is SectorState.UNMARKED}
        self.mark(lost, SectorState.UNREACHABLE)
        return lost

    def counts(self) -> dict[str, int]:
        """Sectors per state, and how many carry the temporary mark (for progress reports)."""
        return count_states((_STATES[c] for c in self._codes.ravel().tolist()), len(self._temporary))

    @property
    def complete(self) -> bool:
        """Step 7's stop: no sector is left unmarked."""
        return not np.any(self._codes == _CODE[SectorState.UNMARKED])

    def picture(self) -> SectorPicture:
        """A frozen copy for display and reports."""
        states = tuple(tuple(_STATES[c] for c in row) for row in self._codes.tolist())
        return SectorPicture(self._x0, self._y0, self._size, self._columns, self._rows,
                             states, frozenset(self._temporary))
