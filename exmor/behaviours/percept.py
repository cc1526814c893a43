"""What every level sees on one tick: sensor readings, the odometry pose, the goal.

Two frames meet here. Poses and goals live in the START frame, the mathematicians' way:
x ahead of the start, y to its left, headings counter-clockwise. The rules speak the
student's way: alpha, beta and phi are positive to the RIGHT. `goal_geometry` is the one
place that turns the first into the second.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

from exmor.behaviours.command import MotionCommand
from exmor.body import SENSOR_COUNT
from exmor.geometry import Pose, wrap_degrees, wrap_radians
from exmor.quick_init import quick_init


class _once:
    """A value computed on first access and kept in the instance's dict (read straight
    from there afterwards). functools.cached_property does the same under a lock that
    costs more, on Python 3.11, than computing a percept's geometry."""

    def __init__(self, compute):
        self.compute = compute
        self.__doc__ = compute.__doc__

    def __set_name__(self, owner, name: str) -> None:
        self.name = name

    def __get__(self, instance, owner=None):
        if instance is None:
            return self
        value = instance.__dict__[self.name] = self.compute(instance)
        return value


_SENSOR_NAMES = tuple(f"{kind}{i}" for kind in ("ir", "amb", "raw") for i in range(SENSOR_COUNT))
"""The rule variables of one percept's sensors, in the order `Percept._inputs` fills them."""

__all__ = ["Goal", "GoalGeometry", "Percept", "Pose", "goal_geometry", "wrap_degrees",
           "wrap_radians"]


@dataclass(frozen=True)
class Goal:
    """Where the goal level should bring the robot, relative to the start pose."""

    x: float  # mm ahead of the start
    y: float  # mm to the left of the start
    # Degrees counter-clockwise from the start heading (None: any), as the user gave them:
    # echoed unchanged in the result, the log and the window; the rules' beta is in degrees.
    heading_deg: float | None = None

    def __post_init__(self) -> None:
        named = [("x", self.x), ("y", self.y)]
        if self.heading_deg is not None:
            named.append(("heading", self.heading_deg))
        for name, value in named:
            if isinstance(value, bool) or not isinstance(value, numbers.Real) \
                    or not math.isfinite(value):
                raise ValueError(f"the goal's {name} must be a finite number, got {value!r}")

    @property
    def heading(self) -> float | None:
        """The heading at the goal in the program's unit (rad), None for any heading."""
        return None if self.heading_deg is None else math.radians(self.heading_deg)

    @staticmethod
    def parse(text: str) -> Goal:
        """Read "X,Y" or "X,Y,HEADING" (mm ahead, mm to the left, degrees counter-clockwise),
        as a student types it on the command line or in the GUI."""
        form = ('a goal is "X,Y" or "X,Y,HEADING": mm ahead of the start, mm to its left, '
                'and the heading at the goal in degrees counter-clockwise, e.g. "300,-100,90"')
        parts = [part.strip() for part in str(text).split(",")]
        if len(parts) not in (2, 3):
            raise ValueError(f"{form}; got {text!r} ({len(parts)} part"
                             f"{'s' if len(parts) != 1 else ''})")
        numbers: list[float] = []
        for label, part in zip(("X", "Y", "HEADING"), parts):
            try:
                number = float(part)
            except ValueError:
                raise ValueError(f"{form}; {label} {part!r} in {text!r} is not a number") \
                    from None
            if not math.isfinite(number):
                raise ValueError(f"{form}; {label} in {text!r} must be finite, got {part!r}")
            numbers.append(number)
        return Goal(*numbers)


@quick_init
@dataclass(frozen=True)
class GoalGeometry:
    """The goal as the rules see it (variables rho, alpha, beta)."""

    rho: float  # mm to the goal
    alpha: float  # deg, bearing of the goal from the heading, positive when it is to the right
    beta: float | None  # deg still to turn right to face the goal heading; None without one


def goal_geometry(pose: Pose, goal: Goal) -> GoalGeometry:
    """rho, alpha and beta of `goal` seen from `pose`. alpha is 0 when the robot stands
    exactly on the goal (there is no direction left to turn to)."""
    dx, dy = goal.x - pose.x, goal.y - pose.y
    rho = math.hypot(dx, dy)
    if rho == 0.0:
        alpha = 0.0
    else:
        bearing_ccw = math.atan2(dy, dx) - pose.heading
        alpha = wrap_degrees(-math.degrees(bearing_ccw))
    beta = None
    if goal.heading_deg is not None:
        beta = wrap_degrees(-(goal.heading_deg - math.degrees(pose.heading)))
    return GoalGeometry(rho, alpha, beta)


@quick_init
@dataclass(frozen=True)
class Percept:
    """One tick's view of the world, shared by all levels (each reads what it needs)."""

    time: float  # s, the run's clock
    raw: tuple[int, ...]  # 8 proximity values 0..1023, larger is nearer
    ambient: tuple[int, ...]  # 8 ambient values 0..1023, larger is darker
    distances: tuple[float, ...]  # 8 distances in mm, math.inf when nothing is seen
    pose: Pose  # odometry
    command: MotionCommand  # the command applied now (decided on the last tick)
    goal: Goal | None = None

    def __post_init__(self) -> None:
        for name in ("raw", "ambient", "distances"):
            values = getattr(self, name)
            if type(values) is tuple and len(values) == SENSOR_COUNT:
                continue  # every tick's case: already what a percept keeps
            values = tuple(values)
            if len(values) != SENSOR_COUNT:
                raise ValueError(f"a percept needs {SENSOR_COUNT} {name} values, "
                                 f"got {len(values)}")
            object.__setattr__(self, name, values)

    @_once
    def geometry(self) -> GoalGeometry | None:
        """rho, alpha, beta of the goal; None without a goal. Computed once per percept
        (the goal level, the session's arrival test and the rules all read it)."""
        return None if self.goal is None else goal_geometry(self.pose, self.goal)

    def with_goal(self, goal: Goal | None) -> Percept:
        """This percept seen towards `goal`: itself when that is already its goal (so its
        geometry and inputs, once computed, are shared), else a copy."""
        if goal is self.goal or goal == self.goal:
            return self
        return dataclasses.replace(self, goal=goal)

    def inputs(self) -> Mapping[str, float]:
        """The rule variables: ir0..ir7 (mm, inf = nothing seen), amb0..amb7, raw0..raw7,
        v, phi, and, with a goal, rho, alpha and beta (beta is 0.0 for a goal without a
        heading: any heading is right, so no turn is needed). Built once per percept and
        shared, read-only, by every level that asks."""
        return self._inputs

    @_once
    def _inputs(self) -> Mapping[str, float]:
        values: dict[str, float] = dict(zip(_SENSOR_NAMES, map(
            float, self.distances + self.ambient + self.raw)))
        values["v"] = float(self.command.v)
        values["phi"] = float(self.command.phi)
        geometry = self.geometry
        if geometry is not None:
            values["rho"] = geometry.rho
            values["alpha"] = geometry.alpha
            values["beta"] = 0.0 if geometry.beta is None else geometry.beta
        return MappingProxyType(values)
