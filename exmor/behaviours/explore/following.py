"""Going once round a wall with it on the robot's left: the outer wall, or an obstacle.

Both of the paper's loops (step 2, the outer wall; step 8, an obstacle) are the same
behaviour: a wall follower drives (by default the shipped `wall_follow_left.rules`, a
decision tree the student can change) while a `LoopTracker` watches for the start. The
exploration level uses `LoopFollower`; `FollowWallLevel` is the same behaviour as a level
of its own (`exmor run --add-level follow-wall`), which ends the run once round.
"""

from __future__ import annotations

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

    def begin(self, percept: Percept) -> None:
        pose = percept.pose
        self.tracker = LoopTracker((pose.x, pose.y, pose.heading),
                                   close_radius=self.close_radius,
                                   leave_radius=self.leave_radius, max_length=self.max_length)

    @property
    def done(self) -> bool:
        return self.tracker is not None and self.tracker.done

    def propose(self, percept: Percept) -> Proposal:
        """This tick's wall-following command (the tracker sees the pose first)."""
        if self.tracker is None:
            self.begin(percept)
        assert self.tracker is not None
        pose = percept.pose
        d = percept.distances
        self.tracker.update(pose.x, pose.y, pose.heading,
                            wall_seen=min(d[0], d[1], d[2]) <= self.wall_seen_mm)
        proposal = Proposal.of(self.controller.decide(percept.inputs()))
        if proposal is None:  # a silent follower: go on straight until a wall turns up
            return Proposal(MotionCommand(self.search_speed, 0.0), fired="straight")
        return proposal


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
