"""A sector's state and the frozen picture of a sector grid that displays, reports and the
run's sector log read (apart from the grid so that readers need none of its marking)."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from enum import Enum

Sector = tuple[int, int]


class SectorState(str, Enum):
    """What the exploration knows of a sector."""

    UNMARKED = "unmarked"
    FREE = "free"
    OBSTACLE = "obstacle"
    UNREACHABLE = "unreachable"


LETTERS = {"u": SectorState.UNMARKED, "f": SectorState.FREE, "o": SectorState.OBSTACLE,
           "x": SectorState.UNREACHABLE}
"""One letter per state in files (a run's sector log)."""
_LETTER = {state: letter for letter, state in LETTERS.items()}


def count_states(states: Iterable[SectorState], temporary: int) -> dict[str, int]:
    """Sectors per state, and how many carry the temporary mark."""
    result = {state.value: 0 for state in SectorState}
    for state in states:
        result[state.value] += 1
    return result | {"temporary": temporary}


@dataclass(frozen=True)
class SectorPicture:
    """An immutable copy of a grid, so displays and reports never see it change under them."""

    x0: float
    y0: float
    size: float
    columns: int
    rows: int
    states: tuple[tuple[SectorState, ...], ...]  # states[j][i]: row j, column i
    temporary: frozenset[Sector]

    def to_json(self) -> dict[str, object]:
        """A plain form for files: each row a string with a letter per sector (`LETTERS`)."""
        return {"x0": self.x0, "y0": self.y0, "size": self.size,
                "rows": ["".join(_LETTER[state] for state in row) for row in self.states],
                "temporary": sorted([i, j] for i, j in self.temporary)}

    @classmethod
    def from_json(cls, data: dict[str, object]) -> SectorPicture:
        """The picture `to_json` wrote; ValueError (saying what was expected) otherwise."""
        if not isinstance(data, dict):
            raise ValueError("expected an object with x0, y0, size, rows and temporary")
        try:
            x0, y0, size = (float(data[k]) for k in ("x0", "y0", "size"))  # type: ignore[arg-type]
            rows, temporary = data["rows"], data["temporary"]
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"expected numbers x0, y0, size and lists rows, temporary ({exc})")
        if not (math.isfinite(x0) and math.isfinite(y0) and math.isfinite(size) and size > 0):
            raise ValueError(f"expected finite x0, y0 and a size above 0, got {x0}, {y0}, {size}")
        if not isinstance(rows, list) or not rows or not all(isinstance(r, str) for r in rows) \
                or len({len(r) for r in rows}) != 1 or not rows[0]:
            raise ValueError("expected `rows`: strings of one length, a letter per sector")
        try:
            states = tuple(tuple(LETTERS[c] for c in row) for row in rows)
        except KeyError as exc:
            raise ValueError(f"unknown sector letter {exc}; expected one of "
                             f"{', '.join(sorted(LETTERS))}") from None
        if not isinstance(temporary, list) or not all(
                isinstance(t, list) and len(t) == 2 and all(isinstance(v, int) for v in t)
                for t in temporary):
            raise ValueError("expected `temporary`: a list of [column, row] pairs")
        return cls(x0, y0, size, len(rows[0]), len(rows), states,
                   frozenset((i, j) for i, j in temporary))

    def counts(self) -> dict[str, int]:
        """Sectors per state and the temporary ones, as SectorGrid.counts."""
        return count_states((s for row in self.states for s in row), len(self.temporary))

