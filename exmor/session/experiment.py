"""One experiment's settings, and turning them into a ready session.

Shared by `exmor run`, `exmor compare` and the window, so that an experiment means the
same thing wherever it is started.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

from exmor.behaviours.levels import LEVEL_ORDER
from exmor.behaviours.registry import ENTRY_POINT_CONTROLLERS
from exmor.behaviours.arbitration import build_stack
from exmor.behaviours.explore.level import ExploreSettings
from exmor.behaviours.percept import Goal
from exmor.calibration import BUILTIN_LIGHTS
from exmor.clock import Clock
from exmor.geometry import from_frame
from exmor.khepera.twin.world import World
from exmor.language.text import format_number
from exmor.language_registry import language_of
from exmor.session.link import Link, builtin_name, open_target, open_twin
from exmor.session.mapping import MapSettings
from exmor.session.options import AUTO_PROFILE, Options, resolve_profile
from exmor.session.robot_choice import robot_json
from exmor.session.runlog import RunLog, carried_settings
from exmor.session.session import Session

DEFAULT_MAX_TIME = 60.0


class ExperimentError(ValueError):
    """Settings or files that cannot make a run; the message says which and why."""


class GoalRefused(ExperimentError):
    """A goal the twin knows the robot cannot stand on: outside the arena or against an
    obstacle. Refused before the run, because the run could only push against the wall
    until its time limit."""


def goal_text(goal: Goal) -> str:
    """The goal as it is typed: "X,Y" or "X,Y,HEADING"."""
    parts = [f"{goal.x:g}", f"{goal.y:g}"]
    if goal.heading_deg is not None:
        parts.append(f"{goal.heading_deg:g}")
    return ",".join(parts)


def goal_problem(world: World, start_world_pose: tuple[float, float, float], goal: Goal,
                 radius: float) -> str | None:
    """Why the robot (a disc of `radius` mm) cannot reach `goal` in `world`, or None.

    The goal is in the start frame; `start_world_pose` (x, y mm, heading rad) places that
    frame in the world. Only the twin knows a world: on a robot nothing is checked."""
    x, y = from_frame(goal.x, goal.y, start_world_pose)
    there = f"({x:.0f}, {y:.0f}) mm in the world"
    if not (0.0 <= x <= world.width and 0.0 <= y <= world.height):
        return (f"goal {goal_text(goal)} lies outside the arena {world.name!r}: it is at "
                f"{there}, the arena spans 0..{world.width:g} x 0..{world.height:g} mm")
    overlap = world.body_overlap(x, y, radius)
    if overlap is not None:
        return (f"goal {goal_text(goal)} cannot be reached: the robot (radius {radius:g} mm) "
                f"standing on it, at {there}, would overlap {overlap}")
    return None


def default_rules(name: str) -> Path:
    """A rule file shipped with the program (`avoid.rules`, `goal.rules`,
    `wall_follow_left.rules`)."""
    return Path(str(resources.files("exmor") / "data" / "rules" / name))


@dataclass(frozen=True)
class Experiment:
    level: str = "forward"
    world: Path | World | None = None  # None with no port: the built-in world
    # (link.builtin_name); a World made in code (exmor.khepera.twin.rooms.generate_room)
    # runs like one read from a file
    port: str | None = None  # a device path or URL instead of a world
    seed: int = 0
    ideal: bool = False
    avoid_file: Path | None = None  # None: the shipped avoid rules; or a plugin controller's name
    forward_file: Path | None = None  # None: the forward level drives straight (e.g. a wall follower)
    goal_file: Path | None = None  # None: the shipped goal rules; or a plugin controller's name
    plugin_levels: tuple[str, ...] = ()  # registered levels stacked on top, in this order
    goal: Goal | None = None
    max_time: float | None = DEFAULT_MAX_TIME
    map: MapSettings | None = None  # mapping on, with these settings
    options: Options = field(default_factory=Options)
    options_path: Path | None = None
    log_path: Path | None = None

    def with_(self, **changes: Any) -> Experiment:
        return replace(self, **changes)

    def controller_file(self, level: str) -> Path | None:
        """The controller file (or a plugin controller's name) a movement level runs: the
        one chosen, else the shipped default. The forward level has none (it drives
        straight) unless the run explores, which follows walls with the shipped follower."""
        if level == "avoid":
            return self.avoid_file or default_rules("avoid.rules")
        if level == "goal":
            return self.goal_file or default_rules("goal.rules")
        if level == "forward":
            if self.forward_file is None and self.level == "explore":
                return default_rules("wall_follow_left.rules")
            return self.forward_file
        return None

    def controller_files(self) -> dict[str, Path]:
        """The controller file of each movement level this run stacks, bottom first."""
        levels = ["avoid"]
        if self.level != "avoid":
            levels.append("forward")
        if self.level in ("goal", "explore"):
            levels.append("goal")
        return {level: path for level in levels
                if (path := self.controller_file(level)) is not None}

    def settings(self) -> dict[str, Any]:
        """What the run log records about how the run was made."""
        files = self.controller_files()
        return {
            "level": self.level,
            "world": (f"<generated: {self.world.name}>" if isinstance(self.world, World)
                      else str(self.world) if self.world
                      else (None if self.port else builtin_name(self.level))),
            "port": self.port,
            "robot": robot_json(self.options.robot.profile),
            "seed": self.seed,
            "ideal": self.ideal,
            "avoid": str(files["avoid"]),
            "forward_controller": str(files["forward"]) if "forward" in files else None,
            "goal_controller": str(files["goal"]) if "goal" in files else None,
            "plugin_levels": list(self.plugin_levels),
            "goal": None if self.goal is None else [self.goal.x, self.goal.y, self.goal.heading_deg],
            "max_time": self.max_time,
            "options": str(self.options_path) if self.options_path else None,
            "map": self.map.describe() if self.map else None,
        }


def _controller(path: Path, level: str, options: Options):
    """A controller file (its language known by its suffix), or a controller registered by
    a plugin under that name."""
    from exmor.behaviours.registry import PluginError, load_controller, registered_names
    from exmor.language import RulesError

    name = str(path)
    if not path.suffix and not path.exists() and name in registered_names(ENTRY_POINT_CONTROLLERS):
        try:
            return load_controller(name)()
        except (PluginError, TypeError) as exc:
            raise ExperimentError(str(exc)) from None

    try:
        return language_of(path).load_controller(path, level=level, names=options.names)
    except RulesError as exc:
        text = "\n".join(d.render() for d in exc.diagnostics)
        raise ExperimentError(text) from None
    except OSError as exc:
        raise ExperimentError(f"{path}: cannot read: {exc.strerror or exc}") from None


def controller_problem(exp: Experiment, level: str, path: Path) -> str | None:
    """Why the controller file (or plugin name) `path` cannot be `level`'s controller with
    the experiment's named values, in the words `build_session` would use; None when it
    can. Nothing is opened but the file."""
    try:
        _controller(path, level, exp.options)
    except ExperimentError as exc:
        return str(exc)
    return None


def build_session(exp: Experiment, *, clock: Clock | None = None,
                  check_goal: bool = True) -> Session:
    """Open the link and stack the levels; ExperimentError for anything the user set wrong.

    On the twin a goal the robot cannot stand on raises GoalRefused (unless `check_goal` is
    False: the window checks goals itself, so that it can still show the arena)."""
    if exp.level not in LEVEL_ORDER:
        raise ExperimentError(f"unknown level {exp.level!r}; levels are {', '.join(LEVEL_ORDER)}")
    if exp.level == "goal" and exp.goal is None:
        raise ExperimentError("the goal level needs a goal: --goal X,Y[,HEADING]")
    if exp.world is not None and exp.port is not None:
        raise ExperimentError("give a world (the twin) or a port (a robot), not both")
    options = exp.options
    try:  # `auto` (built in, it cannot fail) once the link's world says its light
        profile = None if options.sensors.profile == AUTO_PROFILE else \
            resolve_profile(options, exp.options_path)
    except (OSError, ValueError) as exc:
        raise ExperimentError(str(exc)) from None
    made = {level: _controller(path, level, options)
            for level, path in exp.controller_files().items()}
    controllers = {level: _describe(controller) for level, controller in made.items()}
    avoid = made["avoid"]
    forward_controller = made.get("forward")
    goal_controller = made.get("goal")
    try:
        forward_speed = options.forward_speed_mm_s()
    except ValueError as exc:
        raise ExperimentError(str(exc)) from None
    if exp.level in ("map", "explore") and exp.map is None:
        exp = exp.with_(map=MapSettings.from_options(options.map))
    if exp.map is not None and exp.level == "avoid":
        raise ExperimentError("mapping runs with the levels forward and above, not avoid alone")
    escape_follower = None
    if exp.level == "goal":  # exploring handles its own stalls: no escape there
        escape_follower = _controller(default_rules("wall_follow_left.rules"), "forward",
                                      options)
    link = _open_link(exp, clock)
    if profile is None:
        profile = resolve_profile(options, exp.options_path,
                                  None if link.world is None else link.world.light)
    if check_goal:
        problem = twin_goal_problem(link, exp)
        if problem is not None:
            link.close()
            raise GoalRefused(problem)
    sink = None
    if exp.map is not None:
        world = link.world
        try:
            sink = exp.map.make_sink((world.width, world.height) if world is not None else None,
                                     options.robot.body())
        except ValueError as exc:  # a static map over its memory budget
            link.close()
            raise ExperimentError(str(exc)) from None
    levels = build_stack(
        exp.level, avoid=avoid, forward_speed=forward_speed, goal_controller=goal_controller,
        goal=exp.goal, mapping=sink is not None, map_sink=sink,
        distance_tolerance=options.goal.distance_tolerance,
        heading_tolerance=options.goal.heading_tolerance,
        forward_controller=forward_controller, wall_follower=forward_controller,
        explore_settings=ExploreSettings(
            sector=options.explore.sector, time_limit=options.explore.time_limit,
            time_per_sector=options.explore.time_per_sector),
        escape_follower=escape_follower, escape=options.goal.escape, body=options.robot.body())
    try:
        added = _plugin_levels(exp.plugin_levels, levels)
    except ExperimentError:
        link.close()
        raise
    for level in added:  # a wall-following level follows with the forward file, if given
        if hasattr(level, "wall_follower") and exp.forward_file is not None:
            level.wall_follower = forward_controller
    levels += added
    try:
        runlog = RunLog(exp.log_path, carried_settings(
            exp.settings(), world=link.world, options=options,
            programs=exp.controller_files())) if exp.log_path else None
    except OSError as exc:
        link.close()
        raise ExperimentError(f"{exp.log_path}: cannot write the run log: "
                              f"{exc.strerror or exc}") from exc
    return Session(link, levels, options=options, profile=profile, max_time=exp.max_time,
                   runlog=runlog, controllers=controllers, map_sink=sink,
                   map_settings=exp.map)


def calibration_mismatch(session: Session) -> str | None:
    """Why the session's IR distances will be wrong, in words (two lines: what, then what
    it does and what to do): its calibration profile was measured in another light than
    the twin's world is lit by (None: they agree, the profile's light is one ExmoR does not
    know, or a real robot's room)."""
    world, light = session.link.world, session.profile.light
    if world is None or light not in BUILTIN_LIGHTS or light == world.light:
        return None
    nearer = "nearer" if world.light == "daylight" else "farther"
    return (f"IR calibration of {light}, a world lit by {world.light}\nthe calibration "
            f"{session.profile.name!r} was measured in {light}: distances will read {nearer} "
            f"than they are; sensors.profile = \"auto\" takes the world's light "
            f"(docs/calibration.md)")


def goal_at_start(goal: Goal, tolerance: float) -> str | None:
    """Why `goal` is reached before the robot moves: it asks for no heading and lies within
    `tolerance` mm (the goal options' `distance_tolerance`) of the start. Goals are in
    millimetres, and a goal typed in metres (0.4,0.3) is half a millimetre away; the run
    would end at once, "goal reached". None for any other goal."""
    away = math.hypot(goal.x, goal.y)
    if goal.heading_deg is not None or away > tolerance:
        return None
    said = f"{format_number(goal.x)},{format_number(goal.y)}"
    message = (f"the goal {said} is {away:.1f} mm from the start, within the "
               f"{format_number(tolerance)} mm at which a goal counts as reached: the run "
               "ends at once")
    if 0 < max(abs(goal.x), abs(goal.y)) < 10:
        meant = f"{format_number(goal.x * 1000)},{format_number(goal.y * 1000)}"
        message += f" (goals are in millimetres; meant in metres, that goal is {meant})"
    return message


def twin_goal_problem(link: Link, exp: Experiment, goal: Goal | None = None,
                      start_world_pose: tuple[float, float, float] | None = None) -> str | None:
    """Why the goal level's goal (`goal`, else the experiment's) cannot be reached on this
    link's twin, from `start_world_pose` (else where the twin stands now); None when it
    can, when the level has no goal, or on a real robot (nothing is known of its arena)."""
    goal = goal if goal is not None else exp.goal
    twin = link.twin
    if exp.level != "goal" or goal is None or twin is None:
        return None
    return goal_problem(twin.world, start_world_pose or twin.pose, goal, twin.body.radius)


def _describe(controller) -> dict[str, Any]:
    """What the result records of a controller: its file (or name) and its rule count."""
    return {"file": controller.name, "rules": getattr(controller, "rule_count", None)}


def _plugin_levels(names: tuple[str, ...], below: list) -> list:
    from exmor.behaviours.registry import PluginError, load_level

    taken = {level.name for level in below}
    levels = []
    for name in names:
        try:
            level = load_level(name)()
        except (PluginError, ValueError, TypeError) as exc:
            raise ExperimentError(f"level {name!r}: {exc}") from None
        if level.name in taken:
            raise ExperimentError(f"level {name!r} is already in the stack")
        taken.add(level.name)
        levels.append(level)
    return levels


def _open_link(exp: Experiment, clock: Clock | None) -> Link:
    from exmor.khepera.errors import KheperaError
    from exmor.khepera.twin.world_file import WorldError

    try:
        if exp.port is not None:
            return open_target(exp.port, options=exp.options)
        return open_twin(exp.world, seed=exp.seed, ideal=exp.ideal, options=exp.options,
                         clock=clock, level=exp.level)
    except (WorldError, KheperaError, OSError) as exc:
        raise ExperimentError(str(exc)) from None
    except ValueError as exc:  # e.g. a robot whose twin cannot be made (yet)
        what = exp.port or f"the {exp.options.robot.profile.title} twin"
        raise ExperimentError(f"{what} cannot be opened: {exc}") from None
