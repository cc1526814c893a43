"""Arbitration: which level's proposal drives the robot this tick, recorded for all to see.

The paper's architecture is Brooks' subsumption with obstacle avoidance as the reflex
beneath everything: when the avoid level speaks it overrides every level above it (safety
first); otherwise the highest level that proposes acts, because each upper level uses the
ones below it (the goal level wants to go somewhere; forward is its fallback). The one
exception is the goal level's last approach (behaviours.last_approach): a few centimetres
from a goal whose way is clear, a wall beyond the goal does not stop it. Every level
runs every tick with the same percept, passive ones too, so the map sees every reading.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from exmor.behaviours.command import STOP, MotionCommand
from exmor.behaviours.controllers import Controller
from exmor.behaviours.escape import OutlineEscape
from exmor.behaviours.levels import (LEVEL_ORDER, AvoidLevel, ForwardLevel, GoalLevel, Level,
                                     MapLevel, MapSink, Proposal)
from exmor.behaviours.explore.following import default_wall_follower
from exmor.behaviours.explore.level import ExploreLevel, ExploreSettings
from exmor.body import KHEPERA_I, Body
from exmor.behaviours.percept import Goal, Percept
from exmor.quick_init import quick_init

AVOID = "avoid"


@quick_init
@dataclass(frozen=True)
class TickResult:
    """The command of one tick and how it came about (the GUI and the log show it)."""

    command: MotionCommand
    level: str | None  # the level that acted; None when none proposed (the robot stops)
    fired: str | None  # the rule that gave the command, as the acting level reported it
    visited: tuple[str, ...]
    proposals: dict[str, Proposal | None] = field(default_factory=dict)  # by level name


class Arbiter:
    """Runs a stack of levels, bottom (avoid) to top, and picks the acting proposal."""

    def __init__(self, levels: Sequence[Level]) -> None:
        levels = tuple(levels)
        names = [level.name for level in levels]
        twice = sorted({name for name in names if names.count(name) > 1})
        if twice:
            raise ValueError(f"each level may appear once in a stack; twice: {', '.join(twice)}")
        self._levels = levels

    @property
    def levels(self) -> tuple[Level, ...]:
        return self._levels

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(level.name for level in self._levels)

    def tick(self, percept: Percept) -> TickResult:
        proposals: dict[str, Proposal | None] = {}
        for level in self._levels:
            try:
                proposals[level.name] = level.propose(percept)
            except Exception as exc:
                exc.add_note(f"(in level {level.name!r}, at t={percept.time} s)")
                raise
        acting = self._acting_level(proposals)
        if acting is None:
            return TickResult(STOP, None, None, (), proposals)
        chosen = proposals[acting.name]
        assert chosen is not None
        return TickResult(chosen.command, acting.name, chosen.fired, chosen.visited, proposals)

    def _acting_level(self, proposals: dict[str, Proposal | None]) -> Level | None:
        upper = None
        for level in reversed(self._levels):
            if not level.passive and proposals[level.name] is not None:
                upper = level
                break
        if self._levels and self._levels[0].name == AVOID \
                and proposals[AVOID] is not None and not self._levels[0].passive:
            over = upper is not None and upper is not self._levels[0] \
                and proposals[upper.name].over_avoid  # type: ignore[union-attr]
            return upper if over else self._levels[0]
        return upper

    def __repr__(self) -> str:
        return f"<Arbiter {' > '.join(reversed(self.names)) or '(no levels)'}>"


def build_stack(top: str, *, avoid: Controller, forward_speed: float,
                goal_controller: Controller | None = None, goal: Goal | None = None,
                map_sink: MapSink | None = None, mapping: bool = False,
                distance_tolerance: float = 10.0, heading_tolerance: float = 5.0,
                forward_controller: Controller | None = None,
                wall_follower: Controller | None = None,
                explore_settings: ExploreSettings | None = None,
                escape_follower: Controller | None = None,
                escape: bool = True, body: Body = KHEPERA_I) -> list[Level]:
    """The levels that choosing `top` runs, bottom first: a level always comes with all
    the levels below it ("every upper level uses the data and functionality of the lower
    levels"). The map level joins the forward and goal levels only when `mapping` is on; the
    exploration always maps. It steers the goal level (whose `goal` it sets) and drives
    `wall_follower` (default: the shipped left-hand wall follower) along walls. With an
    `escape_follower` (a left-hand wall follower) the goal level escapes along an
    obstacle's outline when it is stuck (exmor.behaviours.escape), while `escape` is on;
    never while exploring, which handles its own stalls. `body` is the robot's (where
    its sensors sit, how wide it is)."""
    if top not in LEVEL_ORDER:
        raise ValueError(f"unknown level {top!r}; the levels are {', '.join(LEVEL_ORDER)}")
    stack: list[Level] = [AvoidLevel(avoid)]
    if top == "avoid":
        return stack
    stack.append(ForwardLevel(forward_speed, controller=forward_controller))
    if top == "forward":
        if mapping:  # mapping runs with any level from 2 up
            stack.append(MapLevel(map_sink))
        return stack
    if top in ("map", "explore") or mapping:
        stack.append(MapLevel(map_sink))
    if top == "map":
        return stack
    if top == "explore" and goal is None:
        goal = Goal(0.0, 0.0)  # the exploration sets the goal level's goal as it goes
    if goal_controller is None or goal is None:
        missing = " and ".join(n for n, v in (("a goal controller", goal_controller),
                                               ("a goal", goal)) if v is None)
        raise ValueError(f"the goal level needs {missing}")
    outline = None
    if escape_follower is not None and top != "explore":
        outline = OutlineEscape(escape_follower, enabled=escape, body=body)
    goal_level = GoalLevel(goal_controller, goal, distance_tolerance=distance_tolerance,
                           heading_tolerance=heading_tolerance, escape=outline, body=body)
    stack.append(goal_level)
    if top == "explore":
        stack.append(ExploreLevel(goal_level, wall_follower or default_wall_follower(),
                                  forward_speed=forward_speed,
                                  settings=explore_settings or ExploreSettings(), body=body))
    return stack
