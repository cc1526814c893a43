"""The paper's behaviour levels: avoid obstacles, drive forward, build a map, reach a goal.

A level reads the tick's percept and proposes a command, or stays silent (returns None).
The movement levels delegate the decision to a controller, so the same level runs a
decision tree or, later, a fuzzy controller. Which proposal acts is the arbiter's business
(arbitration.py), not the levels'. A level may hold lower levels (the exploration level
will steer the goal level by setting its `goal`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from exmor.behaviours.command import STOP, MotionCommand
from exmor.behaviours.controllers import ControlOutput, Controller
from exmor.behaviours.escape import OutlineEscape
from exmor.behaviours.last_approach import passes_avoid
from exmor.behaviours.percept import Goal, Percept
from exmor.body import KHEPERA_I, Body
from exmor.quick_init import quick_init

LEVEL_ORDER: tuple[str, ...] = ("avoid", "forward", "map", "goal", "explore")
"""The built-in levels from bottom to top; choosing one runs it with all below it."""

ARRIVED = "arrived"
"""`fired` of the goal level's proposal when the robot is at the goal."""


@quick_init
@dataclass(frozen=True)
class Proposal:
    """What a level would like the robot to do this tick, and which rule said so."""

    command: MotionCommand
    fired: str | None = None
    visited: tuple[str, ...] = ()
    over_avoid: bool = False  # the goal level's last approach (behaviours.last_approach)

    @staticmethod
    def of(output: ControlOutput | None) -> Proposal | None:
        """A controller's output as a proposal (None stays None: silent)."""
        if output is None:
            return None
        return Proposal(output.command, output.fired, output.visited)


@runtime_checkable
class Level(Protocol):
    """One behaviour level."""

    name: str  # "avoid", "forward", "map", "goal", "explore", or a plugin's name
    passive: bool  # passive levels never command (map building)

    def propose(self, percept: Percept) -> Proposal | None:
        """This tick's proposal, or None to stay silent."""
        ...


@runtime_checkable
class MapSink(Protocol):
    """Whatever builds a map from percepts (the map package supplies real ones)."""

    def update(self, percept: Percept) -> None: ...


class AvoidLevel:
    """Level 1: turns sensor readings into evasive commands; silent when nothing is near,
    so that the levels above drive."""

    name = "avoid"
    passive = False

    def __init__(self, controller: Controller) -> None:
        self.controller = controller

    def propose(self, percept: Percept) -> Proposal | None:
        return Proposal.of(self.controller.decide(percept.inputs()))


class ForwardLevel:
    """Level 2: drives straight ahead at a constant speed, always.

    With a `controller` (e.g. a wall follower), the controller drives instead, and the
    straight drive takes over on the ticks the controller is silent."""

    name = "forward"
    passive = False

    def __init__(self, speed: float, *, controller: Controller | None = None) -> None:
        if not math.isfinite(speed):
            raise ValueError(f"the forward speed must be a finite number of mm/s, got {speed}")
        self.speed = float(speed)
        self.controller = controller

    def propose(self, percept: Percept) -> Proposal | None:
        if self.controller is not None:
            proposal = Proposal.of(self.controller.decide(percept.inputs()))
            if proposal is not None:
                return proposal
        return Proposal(MotionCommand(self.speed, 0.0))


class MapLevel:
    """Level 3, passive: hands every percept to the map builder while mapping is on
    (`enabled` and a sink present), never commands."""

    name = "map"
    passive = True

    def __init__(self, sink: MapSink | None = None) -> None:
        self.sink = sink
        self.enabled = True

    @property
    def mapping(self) -> bool:
        return self.enabled and self.sink is not None

    def propose(self, percept: Percept) -> Proposal | None:
        if self.mapping:
            assert self.sink is not None
            self.sink.update(percept)
        return None


class GoalLevel:
    """Level 4: brings the robot to `goal` (relative to the start pose, with an optional
    heading) and stops it there. The goal may be changed between ticks.

    With an `escape` (exmor.behaviours.escape), a goal stuck at an obstacle is left to the
    escape, which follows the obstacle's outline until the goal is open again."""

    name = "goal"
    passive = False

    def __init__(self, controller: Controller, goal: Goal, *,
                 distance_tolerance: float = 10.0, heading_tolerance: float = 5.0,
                 escape: OutlineEscape | None = None, body: Body = KHEPERA_I) -> None:
        for label, value in (("distance", distance_tolerance), ("heading", heading_tolerance)):
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"the {label} tolerance must be a number >= 0, got {value}")
        self.controller = controller
        self.goal = goal
        self.distance_tolerance = float(distance_tolerance)  # mm
        self.heading_tolerance = float(heading_tolerance)  # deg
        self.escape = escape
        self.body = body  # the robot's: the last approach keeps it clear of what is seen

    @property
    def pursuing(self) -> Goal | None:
        """The goal the level's rules drive to now; None while it escapes along an
        outline (the robot then goes wherever the outline leads)."""
        if self.escape is not None and self.escape.active is not None:
            return None
        return self.goal

    def arrived(self, percept: Percept) -> bool:
        """Within the distance tolerance of the goal and, if the goal has a heading,
        within the heading tolerance of it."""
        geometry = percept.with_goal(self.goal).geometry
        assert geometry is not None
        if geometry.rho > self.distance_tolerance:
            return False
        return geometry.beta is None or abs(geometry.beta) <= self.heading_tolerance

    def propose(self, percept: Percept) -> Proposal | None:
        percept = percept.with_goal(self.goal)  # the rules read rho, alpha, beta of this goal
        if self.arrived(percept):
            return Proposal(STOP, fired=ARRIVED)
        if self.escape is not None:
            geometry = percept.geometry
            assert geometry is not None
            escaping = self.escape.propose(percept, geometry.rho, geometry.alpha)
            if escaping is not None:
                return Proposal.of(escaping)
        proposal = Proposal.of(self.controller.decide(percept.inputs()))
        if proposal is not None and self.escape is not None and self.escape.enabled:
            geometry = percept.geometry
            assert geometry is not None
            if passes_avoid(percept.distances, geometry.rho, geometry.alpha, self.body):
                proposal = Proposal(proposal.command, proposal.fired, proposal.visited, True)
        return proposal
