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

The phases live in their own modules, as parts (mixins) of `ExploreLevel` that share its
state: `outer_wall` (steps 1-6), `navigation` (step 7), `circling` (steps 8-13) and
`recovery`; this module holds the state, the tick that picks the phase, and the report.
"""

from __future__ import annotations

import math

from exmor.behaviours.abilities import CorrectsPose, Explores, Finishes, Pictured, SteersGoal
from exmor.behaviours.command import STOP, MotionCommand
from exmor.behaviours.controllers import Controller
from exmor.behaviours.explore.circling import Circling
from exmor.behaviours.explore.following import LoopFollower
from exmor.behaviours.explore.loop import LoopTracker
from exmor.behaviours.explore.navigation import STALL_PROGRESS_MM, Navigation
from exmor.behaviours.explore.outer_wall import OuterWall, wall_on_left
from exmor.behaviours.explore.picture import ExplorePicture, Phase
from exmor.behaviours.explore.progress import FRONT_PAIR, ProgressWatch
from exmor.behaviours.explore.recovery import Recovery
from exmor.behaviours.explore.sectors import SectorGrid
from exmor.behaviours.explore.settings import ExploreSettings
from exmor.behaviours.explore.trail import Trail
from exmor.behaviours.levels import GoalLevel, Proposal
from exmor.behaviours.percept import Percept, Pose
from exmor.body import KHEPERA_I, Body

__all__ = ["ExploreLevel", "ExplorePicture", "ExploreSettings", "Phase", "wall_on_left"]

SIDES_AND_FRONT = (1, 2, 3, 4)
"""Seeking, and getting near an obstacle before circling it, drive on a heading no wall was
made parallel to: any of these seeing something whose reading never changes while
the odometry runs is being pushed. Not the 90° sensors: alongside a wall met by chance they
read the same while the robot drives on (room 2259, ideal)."""


class ExploreLevel(OuterWall, Navigation, Circling, Recovery,
                   SteersGoal, Finishes, Explores, CorrectsPose, Pictured):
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
        self.inside = 0  # sectors inside the outer wall, once it is known (the time limit)
        self.loops: list[dict[str, object]] = []
        self.finish_time: float | None = None
        self._target: tuple[int, int] | None = None
        self._waypoints: list[tuple[int, int]] = []
        self._target_since = 0.0
        self.stalled = 0  # of `given_up`: targets given up for want of progress
        self._progress: tuple[tuple[int, int] | None, float, float] = (None, math.inf, 0.0)
        self._early_loops: list[list[tuple[float, float]]] = []  # obstacles met first
        self._outer_ring: list[tuple[float, float]] = []  # the path round the outer wall
        self._ring_sectors: set[tuple[int, int]] = set()  # the sectors it crossed
        self._early_trackers: list[LoopTracker] = []
        self._early_again = 0  # of those, loops round an obstacle gone round before
        self._escaping = False
        self._lost_in_a_row = 0  # loops in a row that went round nothing, at one place
        self._lost_at: tuple[float, float] | None = None  # where the last of them began
        self._lost_since_kept = 0  # such loops since the last loop kept, wherever begun
        self._short_loops: list[tuple[int, list[tuple[float, float]]]] = []  # (try, ring)
        self._faint_loops: list[list[tuple[float, float]]] = []  # round things barely seen
        self._circled: set[tuple[int, int]] = set()  # sectors of earlier obstacle loops
        self._obstacle_rings: list[list[tuple[float, float]]] = []  # paths gone round them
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
        self._jumps_failed: set[tuple[int, int]] = set()  # no straight way out of these
        self.trail = Trail()  # the robot's own path: a way back where sectors only guess
        self._retrace: list[tuple[float, float]] = []  # the route along it being driven
        self._retrace_since = 0.0  # when its last point was reached
        self._retrace_failures = 0
        self._retrace_into: tuple[int, int] | None = None  # the sector stepped into at its end
        self._stuck_spots: list[tuple[float, float, tuple[int, int] | None]] = []  # the last
        # recoveries: where, for which target
        self._walk: tuple[float, float, tuple[float, float]] | None = None  # since, mm, last
        self._walked_from: list[tuple[float, float]] = []  # where each walk began
        self._steps_retried = False  # the blocked steps were opened again once
        self._rerouted: set[tuple[int, int]] = set()  # targets kept once for a new way
        self._proposed: MotionCommand | None = None  # navigating: the goal level's, last tick
        self._dither: tuple[tuple[int, int], float, float, list[float], bool] | None = None

    @property
    def finish_outcome(self) -> str:
        """How the run ends once `finished` is set: explored, or stopped (gave up)."""
        return "explored" if self.complete else "stopped"

    @property
    def time_limit(self) -> float:
        """s on the run's clock before the exploration gives up: `time_limit`, or once the
        outer wall is known `time_per_sector` for each sector inside it if that is more (a
        room of 2 x 1.5 m, some 450 sectors, took up to 2,069 s; the generator's rooms of
        under 1 m, some 60, at most about 500 s)."""
        return max(self.settings.time_limit, self.settings.time_per_sector * self.inside)

    def _limit_why(self) -> str:
        settings = self.settings
        if settings.time_per_sector * self.inside > settings.time_limit:
            return (f"{settings.time_per_sector:g} s for each of the {self.inside} sectors "
                    "inside the outer wall: explore.time_per_sector")
        return "a larger room needs a longer explore.time_limit"

    # -- each tick ------------------------------------------------------------------

    def propose(self, percept: Percept) -> Proposal:
        if self.finished is not None:
            return Proposal(STOP, fired="explored")
        if percept.time >= self.time_limit:
            marked = "" if self.grid is None else \
                f", {self.grid.counts()['unmarked']} sectors still unmarked"
            return self._finish(percept, False, f"gave up after {self.time_limit:g} s "
                                f"({self.phase.value}{marked}; {self._limit_why()})")
        if self._moves:
            return self._recovery_move(percept)
        if self.phase is not self._watched_phase:
            self._watched_phase = self.phase
            self._seek_since = percept.time
            self.watch.reset()
        pose = percept.pose
        self.trail.add(pose.x, pose.y)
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
                "time_limit": round(self.time_limit, 1),
                "revisits": self.revisits, "targets_given_up": self.given_up,
                "targets_stalled": self.stalled, "recoveries": list(self.recoveries),
                "loops": list(self.loops)}

