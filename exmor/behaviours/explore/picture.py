"""What the window draws of an exploration: its phase, its sectors and its target.

Apart from the level so that a replay and the window read pictures without the level's logic.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from exmor.behaviours.explore.sector_picture import SectorPicture


class Phase(str, Enum):
    SEEK = "seek the outer wall"
    OUTER = "follow the outer wall"
    NAVIGATE = "navigate to the next sector"
    CIRCLE = "circle an obstacle"
    DONE = "done"


@dataclass(frozen=True)
class ExplorePicture:
    """What the window draws of the exploration at one moment."""

    phase: Phase
    sectors: SectorPicture | None  # None until the outer wall's loop has closed
    target: tuple[int, int] | None

    def to_json(self) -> dict[str, object]:
        return {"phase": self.phase.value,
                "sectors": None if self.sectors is None else self.sectors.to_json(),
                "target": None if self.target is None else list(self.target)}

    @classmethod
    def from_json(cls, data: object) -> ExplorePicture:
        """The picture `to_json` wrote; ValueError (saying what was expected) otherwise."""
        if not isinstance(data, dict):
            raise ValueError("expected an object with phase, sectors and target")
        try:
            phase = Phase(data.get("phase"))
        except ValueError:
            raise ValueError(f"unknown phase {data.get('phase')!r}; expected one of "
                             f"{', '.join(repr(p.value) for p in Phase)}") from None
        sectors = data.get("sectors")
        target = data.get("target")
        if target is not None and not (isinstance(target, list) and len(target) == 2
                                       and all(isinstance(v, int) for v in target)):
            raise ValueError("expected `target`: null or a [column, row] pair")
        return cls(phase, None if sectors is None else SectorPicture.from_json(sectors),
                   None if target is None else (target[0], target[1]))

