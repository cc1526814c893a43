"""What a running session publishes for a window: the latest state, taken at one moment.

The loop must never wait on the window and the window never on the robot: at each tick
the loop stores what a window draws (the last record, the odometry path, the measured
rates, now and then the map image and the exploration's picture) on the session's
`SnapshotBoard`, and the window pulls a `Snapshot` from it at its own pace. The board's
small lock guards only these copies; it never holds up a tick for longer than a copy.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from exmor.path import ThinnedPath
from exmor.session.records import Outcome, RunResult, TickRecord

if TYPE_CHECKING:
    from exmor.session.session import Session, State

log = logging.getLogger(__name__)

PATH_STEP_MM = 2.0
"""The odometry path keeps a point each time the believed pose moved this far."""

RATE_WINDOW_S = 1.0
"""Loop rates are measured over the ticks of about the last second of wall time."""

MAP_IMAGE_EVERY_S = 0.25
"""How often (wall time) the loop thread takes a picture of the map for the window."""

STEP_DWELL_S = 0.064
"""A single step lets the wheels turn this long (run clock) before stopping them, when no
tick has been measured yet: about one tick at 9600 baud."""


@dataclass(frozen=True)
class Rates:
    """Ticks per second on the run's clock and on the wall (None until measured)."""

    run_hz: float | None = None
    wall_hz: float | None = None


@dataclass(frozen=True)
class Snapshot:
    """What the window draws, taken at one moment; the lists are copies."""

    state: State
    ticks: int
    record: TickRecord | None
    odometry_path: list[tuple[float, float]]
    true_path: list[tuple[float, float]]
    rates: Rates
    map_image: Any  # a MapImage, or None when the session builds no map
    error: str | None
    result: RunResult | None
    version: int  # changes whenever something above changed
    exploration: Any = None  # an ExplorePicture while the explore level runs


@dataclass
class _Latest:
    record: TickRecord | None = None
    odometry_path: ThinnedPath = field(default_factory=lambda: ThinnedPath(PATH_STEP_MM))
    times: deque = field(default_factory=deque)  # (run time, wall time) per tick
    map_image: Any = None
    exploration: Any = None
    map_taken: float = 0.0
    error: str | None = None
    version: int = 0


class SnapshotBoard:
    """Fed by the session's loop thread (`on_tick`, `ended`), read from any thread."""

    def __init__(self, session: Session) -> None:
        self.session = session
        self.map_every_s = MAP_IMAGE_EVERY_S  # a window lengthens it while the loop runs free
        self._lock = threading.Lock()
        self._latest = _Latest()

    def snapshot(self) -> Snapshot:
        """The latest state."""
        session = self.session
        with self._lock:
            latest = self._latest
            record = latest.record
            odometry = list(latest.odometry_path)
            rates = _rates(latest.times, time.perf_counter())
            image, error, version = latest.map_image, latest.error, latest.version
            exploration = latest.exploration
        return Snapshot(session.state, session.ticks, record, odometry,
                        list(session.true_path), rates, image, error, session.result,
                        version, exploration)

    def set_error(self, message: str) -> None:
        with self._lock:
            self._latest.error = message
            self._latest.version += 1

    def forget_rates(self) -> None:
        """Measure the rates afresh (after a pause)."""
        with self._lock:
            self._latest.times.clear()

    def tick_dt(self) -> float:
        """The run-clock time of one tick as measured lately (STEP_DWELL_S until then)."""
        with self._lock:
            times = list(self._latest.times)
        if len(times) >= 2 and times[-1][0] > times[0][0]:
            return (times[-1][0] - times[0][0]) / (len(times) - 1)
        return STEP_DWELL_S

    def on_tick(self, record: TickRecord) -> None:
        """The session's listener: runs on the loop thread, so it only stores."""
        wall = time.perf_counter()
        image = None
        take_map = False
        with self._lock:
            latest = self._latest
            if wall - latest.map_taken >= self.map_every_s:
                take_map = True
                latest.map_taken = wall
        exploration = None
        if take_map:
            image = _map_image(self.session)
            exploration = _exploration_picture(self.session)
        pose = record.pose
        with self._lock:
            latest = self._latest
            latest.record = record
            latest.odometry_path.add(pose.x, pose.y)
            times = latest.times
            times.append((record.time, wall))
            while len(times) > 2 and wall - times[0][1] > RATE_WINDOW_S:
                times.popleft()
            if take_map:
                latest.map_image = image
                if exploration != latest.exploration:  # a new object only when it changed
                    latest.exploration = exploration
            latest.version += 1

    def ended(self) -> None:
        """The loop ended: the last pictures show the run as it ended, and a run that
        failed says why."""
        session = self.session
        if session.result is not None and session.result.outcome is Outcome.ERROR:
            self.set_error(session.result.message)
        image, exploration = _map_image(session), _exploration_picture(session)
        with self._lock:
            if image is not None:
                self._latest.map_image = image
            if exploration is not None:
                self._latest.exploration = exploration
            self._latest.version += 1


def _rates(times: deque, wall_now: float) -> Rates:
    if len(times) < 2 or wall_now - times[-1][1] > RATE_WINDOW_S:
        return Rates()  # too few ticks, or none lately (paused, waiting on the link)
    (t0, w0), (t1, w1) = times[0], times[-1]
    n = len(times) - 1
    return Rates(n / (t1 - t0) if t1 > t0 else None, n / (w1 - w0) if w1 > w0 else None)


def _map_image(session: Session) -> Any:
    """The map as an image, when the session builds one (taken on the loop thread, where
    the map is updated, so the picture is never torn)."""
    sink = session.map_sink
    grid = getattr(sink, "grid_map", None) if sink is not None else None
    if grid is None or not hasattr(grid, "probability_image"):
        return None
    try:
        return grid.probability_image()
    except Exception:  # the map is the map package's business; never stop the loop
        log.exception("could not take the map image")
        return None


def _exploration_picture(session: Session) -> Any:
    """The exploration's sectors and phase, when the session explores (taken on the loop
    thread, where the level changes them)."""
    level = session.pictured
    if level is None:
        return None
    try:
        return level.picture()
    except Exception:  # drawing must never stop the loop
        log.exception("could not take the exploration's picture")
        return None
