"""Whether a reading of the position counters could be the robot's.

A stray `h,l,r` line has the shape of a true reply, so shape alone cannot refuse it. What
refuses it is physics: between two readings each wheel can only have turned as fast as the
speeds commanded meanwhile allow. The driver tells this check every motion command and
every reading it takes; a reading outside that window is not taken at once but asked for
again (see `Khepera.command`), so a stray line never makes the odometry jump, while a real
jump (the robot lifted and carried, a wheel pushed) is confirmed by two readings that agree.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from exmor.units import KHEPERA_I_UNITS, WheelUnits

SPEED_MARGIN = 0.25
"""Overshoot allowed over a commanded speed, as a fraction (the speed loop is a PID)..."""
SPEED_MARGIN_MM_S = 2 * KHEPERA_I_UNITS.speed_unit_mm_s
"""...and at least this much, in both directions (small speeds overshoot more): two
Khepera speed units, in the robot's own units."""
LAG_S = 0.05
"""Time added to the interval between two readings: the robot samples its counters a
reply's transit before the host reads them, and that transit varies with the line length
and the serial adapter."""
SLACK_MM = 1.0
"""Wheel travel the counters may differ by in any case: rounding and encoder jitter."""


class CounterCheck:
    """The window of counter values each wheel can have reached since the last reading.

    `now` is the clock replies are timed on: the twin's simulated clock on the twin, the
    monotonic wall clock on a cable.
    """

    def __init__(self, now: Callable[[], float], units: WheelUnits = KHEPERA_I_UNITS) -> None:
        self.now = now
        most = units.max_speed_units
        self._unknown = (-most, most)
        self._margin_units = max(1, round(SPEED_MARGIN_MM_S / units.speed_unit_mm_s))
        self._slack = max(1, round(SLACK_MM / units.mm_per_pulse))
        self._per_second = units.pulses_per_second_per_unit
        self.forget()

    def forget(self) -> None:
        """No reference (at start, after a reset): the next reading is taken as it is."""
        self._last: tuple[int, int] | None = None
        self._last_time = 0.0
        unknown = self._unknown
        self._speed: list[tuple[int, int]] = [unknown, unknown]  # in effect now, per wheel
        self._span: list[tuple[int, int]] = [unknown, unknown]  # since the last reading

    def speeds_set(self, speeds: tuple[int, ...]) -> None:
        """The robot acknowledged wheel speeds (its speed units)."""
        for wheel, v in enumerate(speeds):
            self._speed[wheel] = (v, v)
            lo, hi = self._span[wheel]
            self._span[wheel] = (min(lo, v), max(hi, v))

    def moving_to_position(self) -> None:
        """Position mode: up to the profile's speed, either way."""
        self._speed = [self._unknown, self._unknown]
        self._span = [self._unknown, self._unknown]

    def preset(self, counts: tuple[int, ...]) -> None:
        """The counters were preset: a fresh, exact reference."""
        self._last = (counts[0], counts[1])
        self._last_time = self.now()

    def stopped(self) -> None:
        """The robot restarted: stopped, counters cleared; the next reading is the reference."""
        self.forget()
        self._speed = [(0, 0), (0, 0)]
        self._span = [(0, 0), (0, 0)]

    def plausible(self, counts: tuple[int, int], earlier: tuple[tuple[int, int], float] | None
                  = None) -> bool:
        """Whether `counts`, read just now, can be taken: it lies within reach of the last
        reading taken, or it agrees with the `earlier` refused reading (counts, time), so two
        readings in a row confirm a real jump. A taken reading becomes the reference."""
        t = self.now()
        if self._last is not None and not self._reachable(self._last, counts, self._span,
                                                          t - self._last_time):
            if earlier is None or not self._reachable(earlier[0], counts, [self._unknown] * 2,
                                                      t - earlier[1]):
                return False
        self._last, self._last_time = counts, t
        self._span = list(self._speed)
        return True

    def _reachable(self, before: tuple[int, int], after: tuple[int, int],
                   span: list[tuple[int, int]], seconds: float) -> bool:
        horizon = max(0.0, seconds) + LAG_S
        margin, slack, per_second = self._margin_units, self._slack, self._per_second
        for wheel in (0, 1):
            lo, hi = span[wheel]
            lo, hi = min(lo, 0), max(hi, 0)  # a wheel may also be stalled
            lo -= max(margin, math.ceil(-lo * SPEED_MARGIN))
            hi += max(margin, math.ceil(hi * SPEED_MARGIN))
            change = after[wheel] - before[wheel]
            # a speed unit is this many pulses a second (100 on a Khepera: one per 10 ms)
            if not lo * per_second * horizon - slack <= change <= hi * per_second * horizon + slack:
                return False
        return True

    @property
    def reference(self) -> tuple[int, int] | None:
        return self._last
