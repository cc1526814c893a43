"""The exploration's settings a student may change (the options' [explore] table)."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ExploreSettings:
    """What a student may change about the exploration (the options' [explore] table)."""

    sector: float = 80.0  # mm, the side of a virtual sector
    time_limit: float = 1200.0  # s on the run's clock, then the exploration gives up
    time_per_sector: float = 8.0  # s per sector inside the outer wall: raises the limit
    detect: float = 60.0  # mm: an unknown obstacle this near ahead is circled
    approach: float = 45.0  # mm: before circling, get this near to it
    seek: float = 60.0  # mm: a wall this near on the left or ahead starts step 2
    target_timeout: float = 60.0  # s to reach a target sector, else it is unreachable
    stall_timeout: float = 20.0  # s without getting STALL_PROGRESS_MM nearer the next waypoint
    revisit_share: float = 0.6  # a loop whose sectors are this much known is a revisit

    def __post_init__(self) -> None:
        for name in ("sector", "time_limit", "detect", "approach", "seek", "target_timeout",
                     "stall_timeout"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"the exploration's {name} must be a positive number, "
                                 f"got {value}")
        if not (math.isfinite(self.time_per_sector) and self.time_per_sector >= 0):
            raise ValueError("the exploration's time_per_sector must be 0 or more seconds, "
                             f"got {self.time_per_sector}")

