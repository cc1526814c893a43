"""One notion of time, injected everywhere.

A real robot lives in wall time. The twin can run in simulated time, where sleeping
advances the clock at once: runs are then deterministic for a seed and go as fast as the
CPU allows. Everything that waits (the control loop, the twin's port) waits through a
`Clock`, so the same code serves both.
"""

from __future__ import annotations

import threading
import time
from typing import Protocol


class Clock(Protocol):
    """What the loop and the twin need of time: a reading and a way to wait."""

    def now(self) -> float:
        """Seconds since an arbitrary origin, never decreasing."""
        ...

    def sleep_until(self, t: float) -> None:
        """Return once `now()` has reached `t` (at once if it already has)."""
        ...

    def sleep(self, seconds: float) -> None:
        """Wait `seconds` of this clock's time."""
        ...


class SimClock:
    """Simulated time: waiting moves the clock forward instantly."""

    def __init__(self, start: float = 0.0) -> None:
        self._t = float(start)
        self._lock = threading.Lock()

    def now(self) -> float:
        return self._t

    def sleep_until(self, t: float) -> None:
        with self._lock:
            if t > self._t:
                self._t = float(t)

    def sleep(self, seconds: float) -> None:
        if seconds > 0:
            self.sleep_until(self._t + seconds)

    def __repr__(self) -> str:
        return f"SimClock(t={self._t:.6f})"


class WallClock:
    """Real time from the monotonic clock, optionally sped up by `rate`.

    `rate=2.0` makes one second of wall time count as two: the twin then moves twice as
    fast as a real robot would, which the window offers as a speed setting.
    """

    def __init__(self, rate: float = 1.0) -> None:
        if rate <= 0:
            raise ValueError(f"clock rate must be positive, got {rate}")
        self._rate = float(rate)
        self._origin_wall = time.monotonic()
        self._origin_t = 0.0

    @property
    def rate(self) -> float:
        return self._rate

    @rate.setter
    def rate(self, rate: float) -> None:
        if rate <= 0:
            raise ValueError(f"clock rate must be positive, got {rate}")
        # Re-anchor so that time stays continuous across the change.
        self._origin_t = self.now()
        self._origin_wall = time.monotonic()
        self._rate = float(rate)

    def now(self) -> float:
        return self._origin_t + (time.monotonic() - self._origin_wall) * self._rate

    def sleep_until(self, t: float) -> None:
        while True:
            left = t - self.now()
            if left <= 0:
                return
            time.sleep(left / self._rate)

    def sleep(self, seconds: float) -> None:
        if seconds > 0:
            self.sleep_until(self.now() + seconds)

    def __repr__(self) -> str:
        return f"WallClock(rate={self._rate})"


class PacedClock(SimClock):
    """Simulated time, paced against the wall clock at a rate that may change while running.

    Time moves only when someone waits (`sleep_until`), as with `SimClock`, so runs stay
    deterministic for a seed; but each wait also takes `(t - now) / rate` seconds of real
    time. `rate=1` shows the twin in real time, `2` twice as fast, `None` as fast as the
    CPU allows. The window offers these as the twin's speed.
    """

    def __init__(self, rate: float | None = 1.0, start: float = 0.0) -> None:
        super().__init__(start)
        self.rate = rate

    @property
    def rate(self) -> float | None:
        return self._rate

    @rate.setter
    def rate(self, rate: float | None) -> None:
        if rate is not None and not rate > 0:
            raise ValueError(f"clock rate must be positive or None, got {rate}")
        self._rate = rate

    def sleep_until(self, t: float) -> None:
        left = t - self._t
        rate = self._rate
        if left > 0 and rate is not None:
            time.sleep(left / rate)
        super().sleep_until(t)

    def __repr__(self) -> str:
        return f"PacedClock(t={self._t:.6f}, rate={self._rate})"
