"""Dead reckoning from the wheel encoders: where the robot believes it is.

Between two readings of the counters the wheels are taken to have turned at constant
speeds, so the robot moved on a circular arc (a straight line and a turn on the spot are
its limits; `exmor.geometry.arc_step`). Integrating that arc exactly, instead of a straight step, makes the belief
independent of how often the counters are read; what remains is the real error of
odometry (wheel slip, bumps), which the paper names as the main limit of its maps.
"""

from __future__ import annotations

import math
import operator

from exmor import units
from exmor.geometry import Pose, arc_step

__all__ = ["COUNTER_BITS", "Odometry", "arc_step", "counter_step"]

COUNTER_BITS = 32
"""The Khepera's position counters are signed 32-bit integers; they wrap around."""

_COUNTER_MODULUS = 1 << COUNTER_BITS
_COUNTER_HALF = 1 << (COUNTER_BITS - 1)


def counter_step(previous: int, current: int) -> int:
    """Pulses counted from `previous` to `current`, across a 32-bit wrap-around if the
    counter passed one (the shorter way round: no wheel turns 2**31 pulses between reads)."""
    step = (current - previous) % _COUNTER_MODULUS
    return step - _COUNTER_MODULUS if step >= _COUNTER_HALF else step


class Odometry:
    """Turns successive counter readings (`H`) into a pose in the start frame."""

    def __init__(self, wheel_base: float, mm_per_pulse: float = units.MM_PER_PULSE) -> None:
        for name, value in (("wheel base", wheel_base), ("mm per pulse", mm_per_pulse)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"the {name} must be a positive number, got {value!r}")
        self.wheel_base = float(wheel_base)
        self.mm_per_pulse = float(mm_per_pulse)
        self._counts = (0, 0)
        self._pose = Pose()
        self._distance = 0.0

    def reset(self, counts: tuple[int, int] = (0, 0), pose: Pose = Pose()) -> None:
        """Start afresh: `counts` are the counters now (after `G,0,0`: zeros), `pose` the
        belief that goes with them; the travelled distance starts again at 0."""
        self._counts = _as_counts(counts)
        self._pose = pose
        self._distance = 0.0

    def correct(self, pose: Pose) -> None:
        """The belief was found wrong (by what the sensors showed meanwhile): `pose` from
        now on; the counters and the travelled distance go on."""
        self._pose = pose

    def update(self, counts: tuple[int, int]) -> Pose:
        """Move the belief along the arc the wheels made since the last reading."""
        left, right = _as_counts(counts)
        left_mm = counter_step(self._counts[0], left) * self.mm_per_pulse
        right_mm = counter_step(self._counts[1], right) * self.mm_per_pulse
        self._counts = (left, right)
        self._pose = arc_step(self._pose, left_mm, right_mm, self.wheel_base)
        self._distance += abs(left_mm + right_mm) / 2.0
        return self._pose

    @property
    def pose(self) -> Pose:
        """The current belief (heading wrapped to (-pi, pi])."""
        return self._pose

    @property
    def counts(self) -> tuple[int, int]:
        """The last counter reading."""
        return self._counts

    @property
    def distance(self) -> float:
        """Total distance the centre travelled since the reset, forwards or backwards, mm
        (a turn on the spot adds nothing)."""
        return self._distance


def _as_counts(counts: tuple[int, int]) -> tuple[int, int]:
    left, right = counts
    return operator.index(left), operator.index(right)
