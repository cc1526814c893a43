"""Noticing that the robot is stuck, whatever level drives it.

A robot that pushes against a sharp vertex keeps its wheels turning, so its odometry runs
on and a watch on the odometry alone sees it "moving". What gives it away is what the
session knows on every robot, real or twin: the command (it is asked to move), the
odometry pose (it gets no nearer where the acting level wants to go), and which level and
rule acted (two of them take turns many times a second). The detector is fed one `Sample`
a tick and reports each stall once, as a `Stall` that grows until the robot gets going
again. It knows nothing of worlds: where a stall happened is the caller's business.
"""

from __future__ import annotations

import math
from collections import Counter, deque
from dataclasses import dataclass, field

from exmor.behaviours.command import MotionCommand
from exmor.behaviours.percept import Goal, Pose
from exmor.quick_init import quick_init

NO_PROGRESS = "no_progress"
"""Asked to move for a whole window, and no nearer the goal (or never farther from where
the window began) than `StallSettings.progress`."""

DITHER = "dither"
"""The same, while two (level, rule) pairs took turns at least `switches` times."""


@dataclass(frozen=True)
class StallSettings:
    """How long and how little counts as stuck."""

    window: float = 10.0  # s of run time looked at
    progress: float = 30.0  # mm: getting this much nearer the goal (or away) is progress
    switches: int = 8  # changes between the two commonest (level, rule) pairs: dithering
    pair_share: float = 0.8  # ... which together acted on at least this share of the ticks
    moving_share: float = 0.8  # commanded to move on at least this share of the ticks
    resume: float = 3.0  # s of progress-free-of-dither before an ongoing stall is over


@quick_init
@dataclass(frozen=True)
class Sample:
    """What the detector needs of one tick."""

    time: float  # s, the run's clock
    pose: Pose  # odometry
    command: MotionCommand  # decided this tick
    level: str | None  # the level that acted
    fired: str | None  # the rule (or label) it reported
    target: Goal | None = None  # where the acting levels want to go, when that is known


@dataclass
class Stall:
    """One episode of being stuck, from `start` to `end` (None while it lasts)."""

    start: float  # s, when the window that showed it began
    kind: str  # NO_PROGRESS or DITHER
    pose: Pose  # odometry at the start
    pairs: tuple[tuple[str | None, str | None], ...]  # the (level, rule) pairs that acted most
    detected: float = 0.0  # s, when the detector saw it
    end: float | None = None
    last: float = 0.0  # s, the last tick seen while it lasted
    where: str | None = None  # in words, filled in by whoever knows the world
    true_pose: Pose | None = None  # on the twin, the true pose (start frame) at detection
    extra: dict = field(default_factory=dict)

    @property
    def ongoing(self) -> bool:
        return self.end is None

    def duration(self, now: float | None = None) -> float:
        """Seconds stuck: to the end, or to `now` (default: the last tick seen)."""
        stop = self.end if self.end is not None else (now if now is not None else self.last)
        return max(0.0, stop - self.start)

    def pairs_text(self) -> str:
        """'avoid rule 2 and goal rule 2'."""
        return " and ".join(_pair_text(level, rule) for level, rule in self.pairs) or "no level"

    def describe(self, now: float | None = None) -> str:
        """The stall in plain words, e.g. 'stuck at the triangle (obstacle[2]) for 12 s:
        avoid rule 2 and goal rule 2 alternate'."""
        place = f" at {self.where}" if self.where else ""
        seconds = self.duration(now)
        if self.kind == DITHER:
            what = f"{self.pairs_text()} alternate"
        else:
            what = f"{self.pairs_text()} drove, no progress"
        return f"stuck{place} for {seconds:.0f} s: {what}"

    def to_json(self) -> dict:
        def pose(p: Pose | None) -> dict | None:
            if p is None:
                return None
            return {"x": round(p.x, 1), "y": round(p.y, 1),
                    "heading": round(math.degrees(p.heading), 1)}

        return {
            "start": round(self.start, 2),
            "detected": round(self.detected, 2),
            "end": None if self.end is None else round(self.end, 2),
            "duration": round(self.duration(), 2),
            "kind": self.kind,
            "levels": [{"level": level, "rule": rule} for level, rule in self.pairs],
            "where": self.where,
            "pose": pose(self.pose),
            "true_pose": pose(self.true_pose),
            "text": self.describe(),
            **self.extra,
        }


def _pair_text(level: str | None, rule: str | None) -> str:
    if level is None:
        return "no level"
    if rule is None:
        return level
    return f"{level} rule {rule}" if rule.isdigit() else f"{level} ({rule})"


class StallDetector:
    """Fed a `Sample` each tick; `observe` returns a stall the tick it is first seen."""

    def __init__(self, settings: StallSettings | None = None) -> None:
        self.settings = settings or StallSettings()
        self._window: deque[Sample] = deque()
        # kept as samples come and go, so that a tick costs the same however long the
        # window: the samples commanded to move, the neighbours whose targets differ,
        # the samples of each (level, rule), and the neighbours switching between two
        self._moving = 0
        self._target_changes = 0
        self._keys: Counter[tuple] = Counter()
        self._switches: Counter[frozenset] = Counter()
        self.stalls: list[Stall] = []
        self._clear_since: float | None = None

    @property
    def current(self) -> Stall | None:
        """The stall that lasts now, if any."""
        if self.stalls and self.stalls[-1].ongoing:
            return self.stalls[-1]
        return None

    def observe(self, sample: Sample) -> Stall | None:
        """Take one tick; returns the new stall when one starts on this tick."""
        window = self._window
        self._push(sample)
        span = self.settings.window
        while len(window) > 2 and sample.time - window[1].time >= span:
            self._pop()
        verdict = self._verdict() if sample.time - window[0].time >= span else None
        current = self.current
        if current is not None:
            current.last = sample.time
            self._maybe_end(current, sample, verdict)
            return None
        if verdict is None:
            return None
        kind, pairs = verdict
        stall = Stall(start=window[0].time, kind=kind, pose=window[0].pose, pairs=pairs,
                      detected=sample.time, last=sample.time)
        self.stalls.append(stall)
        self._clear_since = None
        return stall

    def finish(self, now: float) -> None:
        """The run ended: a stall that still lasts ends now."""
        current = self.current
        if current is not None:
            current.end = max(current.last, now)

    def _maybe_end(self, stall: Stall, sample: Sample, verdict) -> None:
        """A stall ends once the robot got clear of it: `resume` seconds without the
        window's verdict, or, with a goal, `progress` mm nearer it within `resume` seconds
        (the odometry may have run far away while the wheels slipped, so the window's
        verdict would lag)."""
        s = self.settings
        if verdict is None:
            if self._clear_since is None:
                self._clear_since = sample.time
            if sample.time - self._clear_since >= s.resume:
                self._close(stall, self._clear_since)
            return
        self._clear_since = None
        if sample.target is None:
            return
        before = next((x for x in self._window if x.time >= sample.time - s.resume), None)
        if before is None or before.target != sample.target or before is sample:
            return
        if _progress(before.pose, sample.pose, sample.target) >= s.progress:
            self._close(stall, before.time)

    def _close(self, stall: Stall, end: float) -> None:
        stall.end = end
        self._clear_since = None
        self._window.clear()  # a new stall needs a whole new window
        self._moving = self._target_changes = 0
        self._keys.clear()
        self._switches.clear()

    def _push(self, sample: Sample) -> None:
        window = self._window
        key = (sample.level, sample.fired)
        if window:
            last = window[-1]
            if last.target != sample.target:
                self._target_changes += 1
            before = (last.level, last.fired)
            if before != key:
                self._switches[frozenset((before, key))] += 1
        self._moving += _moving(sample)
        self._keys[key] += 1
        window.append(sample)

    def _pop(self) -> None:
        window = self._window
        gone = window.popleft()
        self._moving -= _moving(gone)
        first = window[0]
        if gone.target != first.target:
            self._target_changes -= 1
        key, after = (gone.level, gone.fired), (first.level, first.fired)
        _decrement(self._keys, key)
        if key != after:
            _decrement(self._switches, frozenset((key, after)))

    def _verdict(self) -> tuple[str, tuple] | None:
        """(kind, pairs) when the window shows a stall, else None."""
        s = self.settings
        window = self._window
        if self._moving < s.moving_share * len(window):
            return None  # standing still on purpose (at the goal, paused by a level)
        first, last = window[0], window[-1]
        target = first.target if self._target_changes == 0 else None
        if target is not None:
            rho0 = math.hypot(target.x - first.pose.x, target.y - first.pose.y)
            if rho0 - math.hypot(target.x - last.pose.x, target.y - last.pose.y) >= s.progress:
                return None  # the usual tick: nearer now, so nearer at the nearest too
            nearest = min(math.hypot(target.x - x.pose.x, target.y - x.pose.y)
                          for x in window)
            progress = rho0 - nearest  # how much nearer the goal it ever got
        else:
            x0, y0 = first.pose.x, first.pose.y
            progress = math.hypot(last.pose.x - x0, last.pose.y - y0)
            # back where it was: did it ever get away? (an exploration went out to an
            # obstacle and back along it in 10 s); the first pose that far answers it
            if progress < s.progress and any(math.hypot(x.pose.x - x0, x.pose.y - y0)
                                             >= s.progress for x in window):
                return None
        if progress >= s.progress:
            return None
        counts = self._keys.most_common(3)
        if any(one[1] == other[1] for one, other in zip(counts, counts[1:])):
            # A tie: the first of the window's (level, rule) comes first, as it does
            # in a count made afresh (rare: the counts are of hundreds of ticks).
            counts = Counter((x.level, x.fired) for x in window).most_common(2)
        counts = counts[:2]
        pairs = tuple(key for key, _ in counts)
        if len(counts) == 2 and counts[0][1] + counts[1][1] >= s.pair_share * len(window):
            if self._switches[frozenset(pairs)] >= s.switches:
                return DITHER, pairs
        return NO_PROGRESS, pairs


def _decrement(counter: Counter, key: object) -> None:
    """One fewer of `key`, forgotten at none (a count made afresh would not list it)."""
    left = counter[key] - 1
    if left:
        counter[key] = left
    else:
        del counter[key]


def _moving(sample: Sample) -> int:
    """1 when the sample's command asks the robot to move, else 0."""
    return int(sample.command.v != 0 or sample.command.phi != 0)


def _progress(origin: Pose, pose: Pose, target: Goal | None) -> float:
    """How far `pose` got from `origin`: nearer `target` when there is one, else away."""
    if target is None:
        return math.hypot(pose.x - origin.x, pose.y - origin.y)
    return (math.hypot(target.x - origin.x, target.y - origin.y)
            - math.hypot(target.x - pose.x, target.y - pose.y))
