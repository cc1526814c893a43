"""What a run leaves behind: one record per tick, and the result at its end."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from exmor.behaviours.command import MotionCommand
from exmor.behaviours.percept import Goal, Percept, Pose
from exmor.quick_init import quick_init


class Outcome(str, Enum):
    GOAL_REACHED = "goal_reached"
    TIME_LIMIT = "time_limit"
    EXPLORED = "explored"
    LOOP_CLOSED = "loop_closed"  # a wall-following level went once round
    STOPPED = "stopped"
    INTERRUPTED = "interrupted"  # by a signal: Ctrl-C (SIGINT) or SIGTERM
    ERROR = "error"


@quick_init
@dataclass(frozen=True)
class TickRecord:
    """Everything the loop saw and did in one tick (a row of the run log)."""

    tick: int
    time: float  # s on the run's clock, from the start of the run
    raw: tuple[int, ...]
    distances: tuple[float, ...]  # mm, inf = nothing seen
    ambient: tuple[int, ...]
    pose: Pose  # odometry, start frame
    true_pose: Pose | None  # twin only, start frame
    command: MotionCommand
    wheels: tuple[int, int]  # what was sent with D
    level: str | None  # the level that acted
    fired: str | None  # the rule (or other label) that gave the command
    visited: tuple[str, ...] = ()
    stall: str | None = None  # while the robot is stuck: the stall in plain words
    goal: Goal | None = None  # the goal level's goal on this tick (start frame)
    percept: Percept | None = field(default=None, repr=False, compare=False)
    """What the levels saw (live runs only), so the window can explain the fired rule at
    display rate (exmor.session.explain) without the loop computing it every tick."""


def pose_json(pose: Pose | None) -> dict[str, float] | None:
    if pose is None:
        return None
    return {"x": round(pose.x, 2), "y": round(pose.y, 2),
            "heading": round(math.degrees(pose.heading), 2)}


@dataclass
class RunResult:
    outcome: Outcome
    sim_time: float
    wall_time: float
    ticks: int
    pose: Pose
    true_pose: Pose | None = None
    path_length: float | None = None  # mm, true path on the twin
    collisions: int | None = None  # contacts with obstacles, twin only
    contact_time: float | None = None  # s the body was blocked by them, twin only
    goal: Goal | None = None
    goal_error: dict[str, float | None] | None = None
    controllers: dict[str, dict[str, Any]] = field(default_factory=dict)
    message: str = ""  # why the run ended, in plain words
    link_failed: bool = False  # ended because the link to the robot failed
    extra: dict[str, Any] = field(default_factory=dict)  # later levels add map, exploration

    def to_json(self) -> dict[str, Any]:
        goal = None
        if self.goal is not None:
            goal = {"x": self.goal.x, "y": self.goal.y, "heading": self.goal.heading_deg}
        data: dict[str, Any] = {
            "outcome": self.outcome.value,
            "message": self.message,
            "link_failed": self.link_failed,
            "sim_time": round(self.sim_time, 4),
            "wall_time": round(self.wall_time, 4),
            "ticks": self.ticks,
            "path_length": None if self.path_length is None else round(self.path_length, 1),
            "collisions": self.collisions,
            "contact_time": None if self.contact_time is None else round(self.contact_time, 2),
            "pose": pose_json(self.pose),
            "true_pose": pose_json(self.true_pose),
            "goal": goal,
            "goal_error": self.goal_error,
            "controllers": self.controllers,
        }
        data.update(self.extra)
        return data
