"""Level 5: explore an unknown closed environment completely (the paper's section 3.3).

The level runs the paper's fourteen steps as phases, on top of the lower levels:

- *seek* (step 1): drive straight until a wall is near (the robot usually starts at one);
- *outer wall* (step 2): follow the wall on the left once round (`LoopFollower`);
- steps 3-6 when that loop closes: the sector array over the travelled extent, the loop's
  sectors "obstacle", what lies outside them "unreachable" (`SectorGrid`);
- *navigate* (step 7): to the nearest unmarked sector along a path over the sector grid,
  sector centre by sector centre, through the goal level (it sets the goal level's goal and
  uses its proposal), marking each sector it enters "free";
- *circle* (step 8), when a front sensor sees something in a sector not known as obstacle:
  follow that obstacle once round; steps 9-13 when the loop closes (`enclose_obstacle`);
  then back to navigating (step 14), until every sector is marked.

The avoid level beneath still overrides every command near an obstacle.

Position accuracy is the paper's known weakness: with odometry drift a known obstacle or the
outer wall may be taken for a new one and circled again. Such loops are counted as
`revisits`; a circle that turns clockwise far enough to be following the outer wall is cut
short, a loop that never closes is abandoned at a length bound, a sector that cannot be
reached in `target_timeout` seconds is marked unreachable, and the whole exploration gives up
after `time_limit` seconds with the reason — it never loops forever. Every phase runs under
a `ProgressWatch`; when the robot makes no progress (on the spot, turning on the spot,
pushing), `_recover` switches to a plan of that phase's own (docs/explore.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from exmor.behaviours.abilities import CorrectsPose, Explores, Finishes, Pictured, SteersGoal
from exmor.behaviours.command import STOP, MotionCommand
from exmor.behaviours.controllers import Controller
from exmor.behaviours.explore.following import WALL_SEEN_MM, LoopFollower
from exmor.behaviours.explore.loop import OBSTACLE, LoopTracker, encloses
from exmor.behaviours.explore.progress import FRONT_PAIR, ProgressWatch
from exmor.behaviours.explore.sectors import SectorGrid, SectorPicture, SectorState
from exmor.behaviours.levels import ARRIVED, GoalLevel, Proposal
from exmor.behaviours.percept import Goal, Percept, Pose
from exmor.body import KHEPERA_I, Body
from exmor.maps.model import readings_from_percept

APPROACH_S = 5.0
"""Seconds to get near an obstacle before circling it from wherever the robot is."""

OUTER_WALL_TURN_DEG = 225.0
"""A circle that has turned this far clockwise is following the outer wall, not an
obstacle: going round an obstacle with it on the left turns counter-clockwise, and getting
the obstacle onto the left turns only about a quarter turn the other way. The circle is cut
short there (a revisit) rather than going a lap and a half round the room."""

STALL_PROGRESS_MM = 30.0
"""Getting this much nearer the next waypoint counts as progress. A robot wedged against
something its sensors cannot see (a sharp vertex between two IR cones) while the goal level
and the avoid level take turns makes none, though its wheels turn and its odometry runs on:
after `stall_timeout` seconds of that its target is given up, as after `target_timeout`."""

ESCAPE_TURN_S = 4.0
"""Turning away from an obstacle met first (until the robot faces away from the middle of
its loop) lasts at most this long: between two walls something is always near, and turning
until nothing is would turn on the spot for ever."""

ALIGN_TURN_S = 4.0
"""Before following a wall, the robot turns right until its front is clear and the wall is
not on its right only (at most this long: two thirds of a turn), so the wall is on its
left when following starts: met head on or on the right, the left-hand follower (or the
avoid level) would turn it left, the wall would end up on its right and the follower curve
about in free space looking for a wall on its left. Turning right takes a wall on the right
past the front sensors to the left, in sight all the way."""

STRAIGHT_LIMIT_MM = 1500.0
"""Following the outer wall, driving straight (within 20°) farther than this is taken for
pushing: longer than any wall of a Khepera arena (the generated rooms reach 1000 mm)."""

WALL_CONTACT_SHARE = 0.5
"""A loop along a wall (the outer wall, or an obstacle met first) has it in sight for most
of its length; one that had it for less than this share curved about in free space and
closed on itself by chance: it went round nothing, is no obstacle met first and no outer
wall, and does not count towards `MAX_EARLY_LOOPS`."""

MIN_OUTER_LOOP_MM = 600.0
"""A loop the outer wall's way round (clockwise) shorter than this went round a pocket
between walls, not a room a Khepera explores (its path along the walls would enclose less
than about 250 x 50 mm): it is no outer wall, and seeking goes on."""

MAX_EARLY_LOOPS = 4
"""Loops gone round the obstacle's way before any went round the outer wall's: at this
many, the longest is taken for the outer wall. With odometry drift and walls jutting out of
it, a lap of the outer wall can add up to a counter-clockwise turn; going round it again
and again would never end."""

SEEK_LIMIT_S = 45.0
"""Seeking straight ahead longer than this finds no wall in any room of a few metres: the
robot is pushing against something it cannot see, and the odometry runs on."""

MAX_RECOVERIES = 3
"""A phase that had to recover this often gives up with its reason (the outer wall: the
exploration ends; a circle or a target: that obstacle or sector only)."""

RECOVERY_BACK_S = 1.0
RECOVERY_TURN = (1.5, MotionCommand(0.0, 60.0))
RECOVERY_DRIVE_S = 2.0
"""The recovery's move: first back a little (away from whatever it touches: the twin's
body, like a real one held by its wheels, does not slide along a vertex it touches, and
turning on the spot or driving on leaves it touching), then a quarter turn to the right
(away from the followed wall on the left), then straight on for a while, so the next plan
starts somewhere else."""

DITHER_S = 5.0
DITHER_SWITCHES = 8
"""Navigating, getting no `STALL_PROGRESS_MM` nearer the waypoint for `DITHER_S` seconds
while the goal level and the avoid level that overrides it took turns this many times in
those seconds is being stuck: the goal level turns it towards the waypoint behind something,
the avoid level curves it away, and at a vertex between two IR cones (which the twin's body,
held by its wheels, does not slide round) the wheels slip and the odometry runs on, some
20 mm/s; after `stall_timeout` (20 s) the frame was off by 300 mm and the rest of the
exploration was drawn in it (room 9105 with noise)."""

DITHER_WHY = (f"the goal and avoid levels took turns {DITHER_SWITCHES} times in {DITHER_S:g} s, "
              f"no nearer the waypoint")

SIDES_AND_FRONT = (0, 1, 2, 3, 4, 5)
"""Seeking, and getting near an obstacle before circling it, drive straight on a heading no
wall was made parallel to: any of these seeing something whose reading never changes while
the odometry runs is being pushed."""

FRONT_SENSORS = (1, 2, 3, 4)
"""The sensors that spot an unknown obstacle on the way (45° and 10° left and right)."""


class Phase(str, Enum):
    SEEK = "seek the outer wall"
    OUTER = "follow the outer wall"
    NAVIGATE = "navigate to the next sector"
    CIRCLE = "circle an obstacle"
    DONE = "done"


@dataclass(frozen=True)
class ExploreSettings:
    """What a student may change about the exploration (the options' [explore] table)."""

    sector: float = 80.0  # mm, the side of a virtual sector
    time_limit: float = 1200.0  # s on the run's clock, then the exploration gives up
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


class ExploreLevel(SteersGoal, Finishes, Explores, CorrectsPose, Pictured):
    """The exploration; it steers `goal_level` and drives the wall follower itself (so the
    goal level's arrivals are waypoints, not the end of the run)."""

    name = "explore"
    passive = False
    report_key = "exploration"

    def __init__(self, goal_level: GoalLevel, wall_follower: Controller, *,
                 forward_speed: float = 40.0, settings: ExploreSettings = ExploreSettings(),
                 body: Body = KHEPERA_I) -> None:
        self.goal_level = goal_level
        self.settings = settings
        self.body = body
        self.forward_speed = forward_speed
        close = max(40.0, 0.5 * settings.sector)
        self.follower = LoopFollower(wall_follower, search_speed=forward_speed,
                                     close_radius=close, leave_radius=2 * close)
        self.phase = Phase.SEEK
        self.grid: SectorGrid | None = None
        self.finished: str | None = None
        self.complete = False
        self.revisits = 0
        self.given_up = 0  # target sectors marked unreachable after the timeout
        self.loops: list[dict[str, object]] = []
        self.finish_time: float | None = None
        self._target: tuple[int, int] | None = None
        self._waypoints: list[tuple[int, int]] = []
        self._target_since = 0.0
        self.stalled = 0  # of `given_up`: targets given up for want of progress
        self._progress: tuple[tuple[int, int] | None, float, float] = (None, math.inf, 0.0)
        self._early_loops: list[list[tuple[float, float]]] = []  # obstacles met first
        self._early_trackers: list[LoopTracker] = []
        self._escaping = False
        self._circled: set[tuple[int, int]] = set()  # sectors of earlier obstacle loops
        self._circle_point = (0.0, 0.0)  # where the obstacle being circled was seen
        self._approach_since = 0.0
        self._failed: dict[tuple[int, int], int] = {}  # sectors where circling failed
        self._escape_since = 0.0
        self._escape_heading = 0.0  # rad, odometry: away from the middle of the loop
        self._align_since: float | None = None  # turning to get the wall on the left
        self._seek_since = 0.0
        self.watch = ProgressWatch(STALL_PROGRESS_MM, settings.stall_timeout)
        self._watched_phase = self.phase
        self._moves: list[tuple[float, MotionCommand, str]] = []  # a recovery's moves: until
        self.recoveries: list[dict[str, object]] = []  # when, which phase, why, what then
        self.pose_correction: Pose | None = None  # the session resets odometry to it
        self._tried: dict[tuple[int, int], int] = {}  # targets given up, times
        self._dithered: set[tuple[int, int]] = set()  # targets backed off from once
        self._proposed: MotionCommand | None = None  # navigating: the goal level's, last tick
        self._dither: tuple[tuple[int, int], float, float, list[float], bool] | None = None

    @property
    def finish_outcome(self) -> str:
        """How the run ends once `finished` is set: explored, or stopped (gave up)."""
        return "explored" if self.complete else "stopped"

    # -- each tick ------------------------------------------------------------------

    def propose(self, percept: Percept) -> Proposal:
        if self.finished is not None:
            return Proposal(STOP, fired="explored")
        if percept.time >= self.settings.time_limit:
            marked = "" if self.grid is None else \
                f", {self.grid.counts()['unmarked']} sectors still unmarked"
            return self._finish(percept, False, f"gave up after {self.settings.time_limit:g} s "
                                f"({self.phase.value}{marked})")
        if self._moves:
            return self._recovery_move(percept)
        if self.phase is not self._watched_phase:
            self._watched_phase = self.phase
            self._seek_since = percept.time
            self.watch.reset()
        pose = percept.pose
        straight = self.phase is Phase.SEEK or (self.phase is Phase.CIRCLE
                                                and self.follower.tracker is None)
        near = SIDES_AND_FRONT if straight else FRONT_PAIR  # no wall held parallel
        if self.watch.update(pose.x, pose.y, pose.heading, percept.time, percept.distances,
                             near, self._straight_limit()):
            return self._recover(percept)
        if self.phase is Phase.SEEK:
            return self._seek(percept)
        if self.phase is Phase.OUTER:
            return self._outer(percept)
        if self.phase is Phase.CIRCLE:
            return self._circle(percept)
        return self._navigate(percept)

    def _seek(self, percept: Percept) -> Proposal:
        d = percept.distances
        if self._escaping:  # an obstacle was met first: turn away from it, then go straight
            off = math.remainder(self._escape_heading - percept.pose.heading, math.tau)
            if abs(off) > math.radians(15) and percept.time - self._escape_since < ESCAPE_TURN_S:
                return Proposal(MotionCommand(0.0, -60.0 if off > 0 else 60.0),
                                fired="explore: turn away")
            self._escaping = False
            self._seek_since = percept.time
        if percept.time - self._seek_since > SEEK_LIMIT_S:
            self.watch.why = f"sought a wall straight ahead for {SEEK_LIMIT_S:g} s"
            return self._recover(percept)
        ahead = min(d[2], d[3])
        if ahead < self.settings.seek or (not self._early_loops and
                                          min(d[0], d[1]) < self.settings.seek):
            if self._early_obstacle_ahead(percept, ahead):
                self._escape(percept)  # the obstacle already gone round: not again
                return Proposal(MotionCommand(0.0, 60.0), fired="explore: known obstacle")
            self.phase = Phase.OUTER
            self.follower.max_length = 20_000.0
            self.follower.tracker = None
            self._align_since = percept.time
            return self._outer(percept)
        return Proposal(MotionCommand(self.forward_speed, 0.0), fired="explore: seek a wall")

    def _outer(self, percept: Percept) -> Proposal:
        if self._align_since is not None:  # first the wall onto the left
            if not wall_on_left(percept.distances, self.settings.seek) \
                    and percept.time - self._align_since < ALIGN_TURN_S:
                return Proposal(MotionCommand(0.0, 60.0), fired="explore: wall on the left")
            self._align_since = None
        proposal = self.follower.propose(percept)
        tracker = self.follower.tracker
        assert tracker is not None
        if not tracker.done:
            return _labelled(proposal, "outer wall")
        if tracker.abandoned:
            return self._finish(percept, False, f"the loop along the outer wall did not close "
                                f"within {tracker.max_length / 1000:g} m")
        if tracker.lost or tracker.contact_length < WALL_CONTACT_SHARE * tracker.length or (
                tracker.kind != OBSTACLE and tracker.length < MIN_OUTER_LOOP_MM):
            # it curved off into free space: no loop round anything, seek on
            self.loops.append(tracker.summary())
            self.phase = Phase.SEEK
            return Proposal(STOP, fired="explore: wall lost")
        if tracker.kind == OBSTACLE and len(self._early_trackers) + 1 < MAX_EARLY_LOOPS:
            # an inner obstacle was the first wall met
            self._early_loops.append(tracker.ring())
            self._early_trackers.append(tracker)
            self.loops.append(tracker.summary())
            self._escape(percept, tracker.points)
            self.phase = Phase.SEEK
            return Proposal(STOP, fired="explore: that was an obstacle")
        if tracker.kind == OBSTACLE:  # loop after loop, and none the outer wall's way round
            loops = [*self._early_trackers, tracker]
            if tracker is not max(loops, key=lambda t: t.length):
                self.loops.append(tracker.summary())  # the earlier ones are listed already
            tracker = max(loops, key=lambda t: t.length)
            self.recoveries.append({
                "time": round(percept.time, 1), "phase": Phase.SEEK.value,
                "why": f"went round {len(loops)} obstacles and found no outer wall",
                "plan": "the longest loop is taken for the outer wall"})
            self._early_loops = [t.ring() for t in loops if t is not tracker]
        self._build_grid(tracker)
        self.phase = Phase.NAVIGATE
        return Proposal(STOP, fired="explore: outer wall done")

    def _build_grid(self, tracker: LoopTracker) -> None:
        """Steps 3-6, and the obstacles met before the outer wall."""
        points = tracker.ring()
        grid = SectorGrid.covering(points, self.settings.sector)
        loop = grid.sectors_on_path(points)
        grid.mark(loop, SectorState.OBSTACLE)
        grid.mark_outside_unreachable()
        for early in self._early_loops:
            grid.enclose_obstacle(grid.sectors_on_path(early))
        self.grid = grid
        self.loops.append(dict(tracker.summary(), sectors=len(set(loop))))
        if tracker.overshot:
            self.revisits += 1
        # a loop round an obstacle is never longer than twice the outer wall's
        self.follower.max_length = 2 * tracker.length + 500.0

    def _navigate(self, percept: Percept) -> Proposal:
        grid = self.grid
        assert grid is not None
        pose = percept.pose
        here = self._sector_here(pose.x, pose.y)
        if grid.state(here) is SectorState.UNMARKED:
            grid.set_state(here, SectorState.FREE)  # step 7: visited
        seen = self._unknown_obstacle_ahead(percept)
        if seen is not None:
            return self._start_circle(percept, seen)
        if self._target is None or grid.state(self._target) is not SectorState.UNMARKED:
            if not self._plan(here, percept.time) and not self._retry(here, percept.time):
                grid.mark_unreachable_from(here)  # what no path reaches: every sector marked
                return self._finish(percept, True, "every sector is marked")
        if percept.time - self._target_since > self.settings.target_timeout:
            return self._give_up_target(percept, "explore: target given up")
        while len(self._waypoints) > 1 and self._waypoints[0] == here:
            self._waypoints.pop(0)  # entering a waypoint's sector is enough on the way
        cx, cy = grid.centre(self._waypoints[0])
        if self._stalled(self._waypoints[0], math.hypot(pose.x - cx, pose.y - cy),
                         percept.time):
            self.stalled += 1
            return self._give_up_target(percept, "explore: no progress, target given up")
        if math.hypot(pose.x - cx, pose.y - cy) <= grid.size / 4:
            self._waypoints.pop(0)  # near the target's centre: its sensors have seen it
            if not self._waypoints:
                self._target = None
            return Proposal(STOP, fired="explore: sector reached")
        if self._dithering(percept, self._waypoints[0], math.hypot(pose.x - cx, pose.y - cy)):
            self.watch.why = DITHER_WHY
            return self._recover(percept)
        self.goal_level.goal = Goal(cx, cy)
        proposal = self.goal_level.propose(percept)
        if proposal is None or proposal.fired == ARRIVED:
            return Proposal(STOP, fired="explore: sector reached")
        self._proposed = proposal.command
        return _labelled(proposal, "goal")

    def _dithering(self, percept: Percept, waypoint: tuple[int, int], distance: float) -> bool:
        """Whether the robot has got no `STALL_PROGRESS_MM` nearer `waypoint` for `DITHER_S`
        seconds while the goal level and the avoid level overriding it took turns
        `DITHER_SWITCHES` times in those seconds."""
        overridden = self._proposed is not None and percept.command != self._proposed
        self._proposed = None
        now = percept.time
        state = self._dither
        if state is None or state[0] != waypoint or distance < state[2] - STALL_PROGRESS_MM:
            self._dither = (waypoint, now, distance, [], overridden)
            return False
        _, since, closest, switches, before = state
        if overridden != before:
            switches.append(now)
        while switches and switches[0] < now - DITHER_S:
            switches.pop(0)
        self._dither = (waypoint, since, closest, switches, overridden)
        return now - since >= DITHER_S and len(switches) >= DITHER_SWITCHES

    def _give_up_target(self, percept: Percept, why: str) -> Proposal:
        """The target sector cannot be reached: unreachable, and the next one is planned.
        It gets one more try later (`_retry`) unless a sensor sees something in it or
        beside it (a wall between the robot and the target)."""
        assert self.grid is not None and self._target is not None
        self.grid.set_state(self._target, SectorState.UNREACHABLE)
        i, j = self._target
        around = [(i, j), (i + 1, j), (i, j + 1), (i - 1, j), (i, j - 1)]
        tries = 2 if self._seen_in(percept, *around) else 1
        self._tried[self._target] = self._tried.get(self._target, 0) + tries
        self.given_up += 1
        self._target = None
        return Proposal(STOP, fired=why)

    def _stalled(self, waypoint: tuple[int, int], distance: float, now: float) -> bool:
        """Whether the robot has got no nearer `waypoint` for `stall_timeout` seconds."""
        towards, closest, since = self._progress
        if waypoint != towards or distance < closest - STALL_PROGRESS_MM:
            self._progress = (waypoint, distance, now)
            return False
        return now - since > self.settings.stall_timeout

    def _plan(self, here: tuple[int, int], now: float) -> bool:
        grid = self.grid
        assert grid is not None
        path = grid.path_to_nearest_unmarked(self._way_in(here))
        if path is None:  # cut off by wall sectors: across them, where the robot has been
            path = grid.path_through_walls(here)
        if path is None:
            return False
        self._target = path[-1]
        self._waypoints = path[1:] or [path[0]]
        self._target_since = now
        self._progress = (None, math.inf, now)
        self._dither = None
        return True

    def _retry(self, here: tuple[int, int], now: float) -> bool:
        """Nothing left to plan for: the targets given up once get one more try, from
        wherever the robot is now (a target given up from one side, as the robot stuck at a
        vertex on the way, can often be reached from another). True when one was planned."""
        grid = self.grid
        assert grid is not None
        again = [s for s, n in self._tried.items()
                 if n == 1 and grid.state(s) is SectorState.UNREACHABLE]
        if not again:
            return False
        for sector in again:
            grid.set_state(sector, SectorState.UNMARKED)
            self._tried[sector] = 2  # given up again, it stays unreachable
        return self._plan(here, now)

    def _seen_in(self, percept: Percept, *sectors: tuple[int, int]) -> bool:
        """Whether a sensor sees something within `detect` mm inside one of `sectors`."""
        grid = self.grid
        assert grid is not None
        for reading in readings_from_percept(percept, self.body):
            d = reading.distance
            if d <= self.settings.detect and grid.sector_of(
                    reading.x + d * math.cos(reading.direction),
                    reading.y + d * math.sin(reading.direction)) in sectors:
                return True
        return False

    def _start_circle(self, percept: Percept, seen: tuple[float, float]) -> Proposal:
        """Step 8: an unknown obstacle seen at `seen`; get near it and go round it."""
        self.phase = Phase.CIRCLE
        self._circle_point = seen
        self._approach_since = percept.time
        self.follower.tracker = None
        return self._circle(percept)

    def _circle(self, percept: Percept) -> Proposal:
        grid = self.grid
        assert grid is not None
        if self.follower.tracker is None:  # first up to the obstacle, then round it
            d = percept.distances  # near ahead, or already alongside on the left
            near = min(d[0], d[1], d[2], d[3], d[4]) < self.settings.approach
            if not near and percept.time - self._approach_since < APPROACH_S:
                return Proposal(MotionCommand(self.forward_speed, 0.0),
                                fired="circle: approach the obstacle")
            self.follower.begin(percept)
        proposal = self.follower.propose(percept)
        tracker = self.follower.tracker
        assert tracker is not None
        cut_short = not tracker.done and \
            tracker.turning <= -math.radians(OUTER_WALL_TURN_DEG)
        if not tracker.done and not cut_short:
            return _labelled(proposal, "circle")
        loop = grid.sectors_on_path(tracker.ring())
        summary = dict(tracker.summary(), sectors=len(set(loop)), cut_short=cut_short)
        self.loops.append(summary)
        self.phase = Phase.NAVIGATE
        self._target = None
        px, py = self._circle_point
        round_it = tracker.closed and encloses(tracker.points, px, py)
        summary["encloses"] = round_it
        if tracker.kind == OBSTACLE and not round_it and not tracker.abandoned:
            # it curved about without going round what it saw (or lost it): nothing to
            # mark, but a sector that keeps showing an obstacle nobody can go round is one
            where = grid.sector_of(px, py)
            if where is not None:
                self._failed[where] = self._failed.get(where, 0) + 1
                if self._failed[where] >= 2:
                    grid.set_state(where, SectorState.OBSTACLE)
            return Proposal(STOP, fired="explore: obstacle lost")
        seen_before = set(loop) & self._circled
        revisit = tracker.kind != OBSTACLE or tracker.overshot or (
            bool(loop) and len(seen_before) >= self.settings.revisit_share * len(set(loop)))
        if revisit:
            self.revisits += 1
        summary["revisit"] = bool(revisit)
        if tracker.kind == OBSTACLE and not tracker.abandoned:
            summary["unreachable"] = len(grid.enclose_obstacle(loop)["unreachable"])
        else:  # the outer wall again, or a loop that never closed: its sectors are walls,
            grid.mark(loop, SectorState.OBSTACLE)  # and so is what it set out to circle
            where = grid.sector_of(px, py)
            if where is not None:
                grid.set_state(where, SectorState.OBSTACLE)
        if tracker.kind == OBSTACLE:
            self._circled |= set(loop)
        return Proposal(STOP, fired="explore: obstacle done")

    # -- no progress ----------------------------------------------------------------

    def _recover(self, percept: Percept) -> Proposal:
        """The watch says this phase makes no progress: a plan of the phase's own."""
        phase, why, pushed_from = self.phase, self.watch.why, self.watch.pushed_from
        dither = why == DITHER_WHY
        self.watch.reset()
        self._dither = None
        before = sum(1 for r in self.recoveries if r["phase"] == phase.value)
        event: dict[str, object] = {"time": round(percept.time, 1), "phase": phase.value,
                                    "why": why}
        self.recoveries.append(event)
        pose = percept.pose
        if pushed_from is not None:  # it has been there all the while: odometry back
            self.pose_correction = Pose(pushed_from[0], pushed_from[1], pose.heading)
            event["odometry_back_mm"] = round(math.dist(pushed_from, (pose.x, pose.y)))
            pose = self.pose_correction
        if phase is Phase.SEEK:  # wedged, or turning between walls: take the wall that is here
            event["plan"] = "follow the wall here"
            self._escaping = False
            self.phase = Phase.OUTER
            self.follower.max_length = 20_000.0
            self.follower.tracker = None
            self._align_since = percept.time
            return Proposal(STOP, fired="explore: stuck seeking, follow the wall here")
        if phase is Phase.OUTER:
            if before + 1 >= MAX_RECOVERIES:
                event["plan"] = "give up"
                return self._finish(percept, False, f"the outer wall could not be followed: "
                                    f"stuck {before + 1} times (last: {why})")
            event["plan"] = "turn away, drive on, follow the wall afresh"
            self.follower.tracker = None  # the loop starts again where the moves end
            return self._start_moves(percept, "stuck following the wall")
        grid = self.grid
        assert grid is not None
        if phase is Phase.CIRCLE:  # cannot get round: what was followed is one obstacle
            event["plan"] = "mark the obstacle as far as it was followed, navigate on"
            tracker = self.follower.tracker
            points = [] if tracker is None else _until(tracker.points, pushed_from)
            loop = grid.sectors_on_path(points)
            if tracker is not None:
                self.loops.append(dict(tracker.summary(), sectors=len(set(loop)), stuck=True))
            reach = self.body.radius + grid.size / 2
            blocked = [grid.sector_of(*self._circle_point),
                       grid.sector_of(pose.x + reach * math.cos(pose.heading),
                                      pose.y + reach * math.sin(pose.heading))]
            grid.mark([*loop, *(b for b in blocked if b is not None)], SectorState.OBSTACLE)
            self._circled |= set(loop)
            self.phase = Phase.NAVIGATE
            self._target = None
            return self._start_moves(percept, "stuck circling")
        if dither and self._target is not None and self._target not in self._dithered:
            # sliding along a wall towards a target behind it, or wedged at a vertex: back
            # off and try on; the second time the target is given up
            self._dithered.add(self._target)
            event["plan"] = "back off, try on"
            return self._start_moves(percept, "stuck navigating", back_only=True)
        # navigating: the waypoint it cannot get to is a gap too narrow to pass only where
        # a sensor shows something; else the avoid level kept it off a wall nearby
        event["plan"] = "the target is given up"
        blocked = self._waypoints[0] if self._waypoints else None
        if blocked is not None and blocked != self._target and grid.passable(blocked) \
                and self._seen_in(percept, blocked):
            grid.set_state(blocked, SectorState.OBSTACLE)
            event["plan"] = "the blocked waypoint, where something is seen, becomes " \
                            "obstacle, the target is given up"
        self._start_moves(percept, "stuck navigating", back_only=dither)
        if self._target is None:
            return Proposal(STOP, fired="explore: no progress")
        self.stalled += 1
        return self._give_up_target(percept, "explore: no progress, target given up")

    def _straight_limit(self) -> float | None:
        """How far a wall follower may drive straight: farther than the room's longest
        wall (known once the outer wall's loop built the grid; else `STRAIGHT_LIMIT_MM`)
        is pushing into a vertex no sensor sees while the odometry runs on."""
        if self.phase not in (Phase.OUTER, Phase.CIRCLE):
            return None
        if self.grid is None:
            return STRAIGHT_LIMIT_MM
        return self.grid.size * (max(self.grid.columns, self.grid.rows) + 2)

    def _start_moves(self, percept: Percept, why: str, back_only: bool = False) -> Proposal:
        """The recovery's moves (only backing off, when the next plan turns the robot
        anyway: navigating on to the next target)."""
        turn_s, turn = RECOVERY_TURN
        back = percept.time + RECOVERY_BACK_S
        self._moves = [(back, MotionCommand(-self.forward_speed, 0.0), f"{why}, back off")]
        if not back_only:
            self._moves += [(back + turn_s, turn, f"{why}, turn away"),
                            (back + turn_s + RECOVERY_DRIVE_S,
                             MotionCommand(self.forward_speed, 0.0), f"{why}, drive on")]
        return self._recovery_move(percept)

    def _recovery_move(self, percept: Percept) -> Proposal:
        while self._moves and percept.time >= self._moves[0][0]:
            self._moves.pop(0)
        if not self._moves:
            self.watch.reset()
            return Proposal(STOP, fired="explore: recovered")
        _, command, label = self._moves[0]
        return Proposal(command, fired=f"explore: {label}")

    def _escape(self, percept: Percept, loop: list[tuple[float, float]] | None = None) -> None:
        """Turn away from the obstacle gone round (`loop`; else the one ahead), then seek."""
        pose = percept.pose
        self._escaping = True
        self._escape_since = percept.time
        if loop:
            cx = sum(p[0] for p in loop) / len(loop)
            cy = sum(p[1] for p in loop) / len(loop)
            self._escape_heading = math.atan2(pose.y - cy, pose.x - cx)
        else:
            self._escape_heading = pose.heading + math.pi

    def _early_obstacle_ahead(self, percept: Percept, ahead: float) -> bool:
        """Whether the wall ahead is an obstacle already gone round (inside its loop)."""
        if not self._early_loops or not math.isfinite(ahead):
            return False
        pose = percept.pose
        reach = self.body.radius + ahead
        px = pose.x + reach * math.cos(pose.heading)
        py = pose.y + reach * math.sin(pose.heading)
        return any(encloses(loop, px, py) for loop in self._early_loops)

    # -- helpers --------------------------------------------------------------------

    def _way_in(self, here: tuple[int, int]) -> tuple[int, int]:
        """Where a path may start: the robot's sector, unless it lies among wall sectors
        with no passable neighbour (as after following the outer wall, in a corner); then
        the nearest passable sector, which the goal level drives to straight."""
        grid = self.grid
        assert grid is not None
        i, j = here
        around = [(i, j), (i + 1, j), (i, j + 1), (i - 1, j), (i, j - 1)]
        if any(grid.contains(s) and grid.passable(s) for s in around):
            return here
        hx, hy = grid.centre(here)
        passable = [(a, b) for a in range(grid.columns) for b in range(grid.rows)
                    if grid.passable((a, b))]
        if not passable:
            return here
        return min(passable, key=lambda s: math.dist(grid.centre(s), (hx, hy)))

    def _sector_here(self, x: float, y: float) -> tuple[int, int]:
        """The robot's sector; the nearest one when odometry has it outside the array."""
        grid = self.grid
        assert grid is not None
        found = grid.sector_of(x, y)
        if found is not None:
            return found
        i = min(max(int((x - grid.x0) // grid.size), 0), grid.columns - 1)
        j = min(max(int((y - grid.y0) // grid.size), 0), grid.rows - 1)
        return (i, j)

    def _unknown_obstacle_ahead(self, percept: Percept) -> tuple[float, float] | None:
        """Where a front sensor sees something near that no known obstacle or wall
        explains (None when there is no such thing)."""
        grid = self.grid
        assert grid is not None
        margin = grid.size / 2
        for reading in readings_from_percept(percept, self.body, FRONT_SENSORS):
            d = reading.distance
            if not d <= self.settings.detect:
                continue
            px = reading.x + d * math.cos(reading.direction)
            py = reading.y + d * math.sin(reading.direction)
            near = [grid.sector_of(px + dx, py + dy)
                    for dx, dy in ((0, 0), (margin, 0), (-margin, 0), (0, margin), (0, -margin))]
            if near[0] is None:
                continue  # beyond the array: the outer wall
            if not any(q is not None and grid.state(q) in (SectorState.OBSTACLE,
                                                           SectorState.UNREACHABLE)
                       for q in near):
                return (px, py)
        return None

    def _finish(self, percept: Percept, complete: bool, reason: str) -> Proposal:
        self.phase = Phase.DONE
        self.complete = complete
        self.finished = ("exploration complete: " if complete else
                         "exploration incomplete: ") + reason
        self.finish_time = percept.time
        return Proposal(STOP, fired="explored" if complete else "explore: gave up")

    # -- what others see ------------------------------------------------------------

    def picture_key(self) -> tuple[object, ...]:
        """Changes whenever `picture()` would: cheap enough to ask every tick."""
        return (self.phase, -1 if self.grid is None else self.grid.version, self._target)

    def picture(self) -> ExplorePicture:
        return ExplorePicture(self.phase, self.grid.picture() if self.grid else None,
                              self._target)

    def report(self) -> dict[str, object]:
        counts = self.grid.counts() if self.grid is not None else None
        if counts is not None:
            counts = {k: v for k, v in counts.items() if k != "temporary"}
            counts["total"] = self.grid.columns * self.grid.rows
        return {"complete": self.complete, "reason": self.finished or self.phase.value,
                "time": None if self.finish_time is None else round(self.finish_time, 2),
                "sector": self.settings.sector, "sectors": counts,
                "revisits": self.revisits, "targets_given_up": self.given_up,
                "targets_stalled": self.stalled, "recoveries": list(self.recoveries),
                "loops": list(self.loops)}


def wall_on_left(distances: tuple[float, ...], front_clear: float) -> bool:
    """Whether a left-hand follower can start here: nothing within `front_clear` mm of the
    front pair, and a wall in sight on the left (90° or 45°) unless none is on the right
    either (then the follower finds one on the left by itself)."""
    d = distances
    if min(d[2], d[3]) < front_clear:
        return False
    return min(d[0], d[1]) <= WALL_SEEN_MM or min(d[4], d[5]) > WALL_SEEN_MM


def _until(points: list[tuple[float, float]],
           end: tuple[float, float] | None) -> list[tuple[float, float]]:
    """`points` up to the one nearest `end` (all of them when `end` is None): a path without
    what the odometry ran on while the robot pushed."""
    if end is None or not points:
        return points
    last = min(range(len(points)), key=lambda k: math.dist(points[k], end))
    return points[:last + 1]


def _labelled(proposal: Proposal, what: str) -> Proposal:
    return Proposal(proposal.command, fired=f"{what}: {proposal.fired}", visited=proposal.visited)
