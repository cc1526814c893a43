"""Going once round a wall with it on the robot's left: the outer wall, or an obstacle.

Both of the paper's loops (step 2, the outer wall; step 8, an obstacle) are the same
behaviour: a wall follower drives (by default the shipped `wall_follow_left.rules`, a
decision tree the student can change) while a `LoopTracker` watches for the start. The
exploration level uses `LoopFollower`; `FollowWallLevel` is the same behaviour as a level
of its own (`exmor run --add-level follow-wall`), which ends the run once round.
"""

from __future__ import annotations

import math

from exmor.behaviours.abilities import Finishes, Reports
from exmor.behaviours.command import STOP, MotionCommand
from exmor.behaviours.controllers import Controller, DecisionTreeController
from exmor.behaviours.explore.loop import LoopTracker
from exmor.behaviours.levels import Proposal
from exmor.behaviours.percept import Percept

WALL_FOLLOWER_RULES = "wall_follow_left.rules"
"""The shipped wall follower (the wall on the left; exmor/data/rules, = examples/rules)."""


def default_wall_follower() -> DecisionTreeController:
    """The shipped left-hand wall follower as a decision tree."""
    from importlib.resources import as_file, files

    with as_file(files("exmor") / "data" / "rules" / WALL_FOLLOWER_RULES) as path:
        return DecisionTreeController.from_file(path, level="forward")


WALL_SEEN_MM = 80.0
"""A wall this near the left (90°, 45°) or the front sensor is in sight."""

REACQUIRE_AFTER_DEG = 360.0
"""Turned left this much with no wall on the left (90°, 45°) while a wall is in sight on
the right: the follower circles beside a wall it never reaches. A circle that turns left
has the walls outside it on the robot's right, and the avoid level turns it away from a
wall met at its right front before the follower turns it onto that wall (room 280036,
e-puck: past a black wall's tip, a circle beside the top wall, lost lap after lap). So the
robot turns left on the spot until that wall is on its left (it passes behind, where the
avoid level does not look), and the follower goes on along it, in the same loop. Along
the outer wall only: round one obstacle, the wall on the right is mostly another one (in
the shipped one_obstacle world it was the outer wall, gone round again for 30 s)."""

STEERED_BY_MM = 60.0
"""A wall on the left this near steers the shipped follower (its `far`); one seen farther
off by the 45° sensor as the circle swings past it does not end the circling."""

REACQUIRE_TURN_DEG_S = -60.0
REACQUIRE_LIMIT_S = 5.0
"""The turn ends after this long (300°) whatever it found."""

_RIGHT = 5  # the right 90° sensor


class LoopFollower:
    """Follows the wall on the left from `begin()` until the tracker says the loop ended."""

    def __init__(self, controller: Controller, *, close_radius: float = 40.0,
                 leave_radius: float = 80.0, max_length: float = 20_000.0,
                 search_speed: float = 40.0) -> None:
        self.controller = controller
        self.close_radius = close_radius
        self.leave_radius = leave_radius
        self.max_length = max_length
        self.search_speed = search_speed  # mm/s, when the follower is silent
        self.wall_seen_mm = WALL_SEEN_MM
        self.tracker: LoopTracker | None = None
        self._reacquire_since: float | None = None  # turning a wall onto the left since
        self._circled = 0.0  # rad turned left since a wall was last on the left
        self._heading: float | None = None

    def begin(self, percept: Percept) -> None:
        pose = percept.pose
        self._reacquire_since, self._circled, self._heading = None, 0.0, None
        self.tracker = LoopTracker((pose.x, pose.y, pose.heading),
                                   close_radius=self.close_radius,
                                   leave_radius=self.leave_radius, max_length=self.max_length)

    @property
    def done(self) -> bool:
        return self.tracker is not None and self.tracker.done

    def propose(self, percept: Percept, *, reacquire: bool = True) -> Proposal:
        """This tick's wall-following command (the tracker sees the pose first).
        `reacquire`: a wall on the right may be turned onto the left after circling
        (`REACQUIRE_AFTER_DEG`); not while going round one obstacle, whose loop another
        wall would take over."""
        if self.tracker is None:
            self.begin(percept)
        assert self.tracker is not None
        pose = percept.pose
        d = percept.distances
        self.tracker.update(pose.x, pose.y, pose.heading,
                            wall_seen=min(d[0], d[1], d[2]) <= self.wall_seen_mm)
        reacquiring = self._reacquiring(percept) if reacquire else None
        if reacquiring is not None:
            return reacquiring
        proposal = Proposal.of(self.controller.decide(percept.inputs()))
        if proposal is None:  # a silent follower: go on straight until a wall turns up
            return Proposal(MotionCommand(self.search_speed, 0.0), fired="straight")
        return proposal

    def _reacquiring(self, percept: Percept) -> Proposal | None:
        """This tick's turn that brings a wall on the right onto the left after circling
        without one there (`REACQUIRE_AFTER_DEG`), or None to let the follower drive."""
        d = percept.distances
        heading = percept.pose.heading
        if self._heading is not None:
            self._circled = max(0.0, self._circled
                                + math.remainder(heading - self._heading, math.tau))
        self._heading = heading
        if min(d[0], d[1]) <= STEERED_BY_MM:
            self._circled, self._reacquire_since = 0.0, None
            return None
        if self._reacquire_since is None:
            if self._circled < math.radians(REACQUIRE_AFTER_DEG) \
                    or d[_RIGHT] > self.wall_seen_mm:
                return None
            self._reacquire_since = percept.time
        if percept.time - self._reacquire_since < REACQUIRE_LIMIT_S:
            return Proposal(MotionCommand(0.0, REACQUIRE_TURN_DEG_S),
                            fired="wall on the right: turn it onto the left")
        self._circled, self._reacquire_since = 0.0, None  # nothing found: circle on
        return None


class FollowWallLevel(Finishes, Reports):
    """Follows the wall on its left once round, then stops and ends the run.

    Stack it on top (`exmor run --add-level follow-wall`): it drives whenever the avoid
    level is silent, with the forward level's controller when one was given (`--forward`).
    The result says how long the loop was and which way it turned."""

    name = "follow-wall"
    passive = False
    report_key = "follow_wall"

    def __init__(self, controller: Controller | None = None) -> None:
        self.follower = LoopFollower(controller or default_wall_follower())
        self.finished: str | None = None

    @property
    def finish_outcome(self) -> str:
        """How the run ends: loop_closed when the loop came back to its start; stopped when
        it was lost (no wall on the left) or abandoned (too long)."""
        tracker = self.follower.tracker
        return "loop_closed" if tracker is not None and tracker.closed else "stopped"

    @property
    def wall_follower(self) -> Controller:
        """The controller that follows the wall; the session puts the forward level's
        controller here when one was given (`exmor run --forward FILE`)."""
        return self.follower.controller

    @wall_follower.setter
    def wall_follower(self, controller: Controller) -> None:
        self.follower.controller = controller

    def propose(self, percept: Percept) -> Proposal | None:
        if self.finished is not None:
            return Proposal(STOP, fired="loop closed")
        proposal = self.follower.propose(percept)
        tracker = self.follower.tracker
        if tracker is not None and tracker.done:
            how = "abandoned" if tracker.abandoned else "lost" if tracker.lost else "closed"
            self.finished = (f"the loop round the {tracker.kind} was {how} after "
                             f"{tracker.length:.0f} mm")
            return Proposal(STOP, fired="loop closed")
        return proposal

    def report(self) -> dict[str, object]:
        tracker = self.follower.tracker
        return {"loop": tracker.summary() if tracker is not None else None}
