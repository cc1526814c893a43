"""What a recorded run ran with, as its sidecar says: the arena, the options, the controller
texts (also those applied while it ran) and the goal.

The sidecar carries the files' texts (`runlog.carried_settings`); an older log only names its
world and options files, which are then looked for beside the log and in the folder the run
was started from.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from exmor.behaviours.percept import Goal
from exmor.khepera.twin.world import World
from exmor.khepera.twin.world_file import WorldError, load_world, parse_world
from exmor.session.link import BUILTIN_BOX, BUILTIN_OPEN_ARENA, builtin_world
from exmor.session.options import Options, OptionsError, load_options, parse_options
from exmor.session.replay_files import ReplayError

def looked_for(log: Path, settings: dict[str, Any], name: str) -> tuple[Path | None, list[Path]]:
    """A file the run named by `name`, if it is still on disk, and the folders it was looked
    for in: as named when absolute, else beside the log, in the folder the run was started
    from (`cwd`), and here."""
    named = Path(name).expanduser()
    if named.is_absolute():
        return (named if named.is_file() else None), [named.parent]
    cwd = settings.get("cwd")
    folders = [log.parent] + ([Path(cwd)] if isinstance(cwd, str) else []) + [Path.cwd()]
    folders = list(dict.fromkeys(folder.resolve() for folder in folders))
    return next((f / named for f in folders if (f / named).is_file()), None), folders


def _carried(log: Path, settings: dict[str, Any], key: str, parse: Any, error: type) -> Any:
    """The file text the sidecar carries under `key`, read by `parse`; None when it carries
    none. Bad content is a ReplayError at its line and column in that text."""
    sidecar = log.with_suffix(".json")
    text = settings.get(key)
    if text is None:
        return None
    if not isinstance(text, str):
        raise ReplayError(f"{sidecar}: settings.{key} should be a file's text, got "
                          f"{type(text).__name__}")
    try:
        return parse(text, source=f"{sidecar} (settings.{key})")
    except error as exc:
        raise ReplayError(str(exc)) from None


def recorded_world(log: Path, settings: dict[str, Any]) -> tuple[World | None, str]:
    """The run's arena and, when there is none to draw, why ("" on a robot)."""
    sidecar = log.with_suffix(".json")
    carried = _carried(log, settings, "world_toml", parse_world, WorldError)
    if carried is not None:
        return carried, ""
    name = settings.get("world")
    if name is None:
        return None, ""  # a robot's run, or a log without its sidecar
    if not isinstance(name, str):
        raise ReplayError(f"{sidecar}: settings.world should be a world file's name, got "
                          f"{name!r}")
    if name in (BUILTIN_BOX, BUILTIN_OPEN_ARENA):
        return builtin_world("goal" if name == BUILTIN_OPEN_ARENA else None), ""
    if name.startswith("<"):
        return None, f"the arena {name} was made for the run and this log does not keep it"
    found, places = looked_for(log, settings, name)
    if found is None:
        folders = ", ".join(str(folder) for folder in places)
        return None, f"the world file {name} is not found (looked in {folders})"
    try:
        return load_world(found), ""
    except (WorldError, OSError) as exc:
        return None, f"the world file cannot be read: {exc}"


def recorded_options(log: Path, settings: dict[str, Any]) -> tuple[Options, str]:
    """The run's options (named values, goal tolerances, the robot's body) and, when they
    are only the defaults standing in for lost ones, why."""
    carried = _carried(log, settings, "options_toml", parse_options, OptionsError)
    if carried is not None:
        return carried, ""
    name = settings.get("options")
    if not isinstance(name, str):
        return Options(), ""  # the run used the defaults (or the log says nothing)
    found, _ = looked_for(log, settings, name)
    if found is not None:
        try:
            return load_options(found), ""
        except OptionsError as exc:
            return Options(), (f"the options file {found} cannot be read ({exc}): the "
                               "default named values are shown")
    return Options(), f"the options file {name} is gone: the default named values are shown"


def recorded_programs(log: Path, settings: dict[str, Any]) -> dict[str, tuple[str, str]]:
    """Per level, the controller file's name and text as the run read them."""
    programs = settings.get("programs") or {}
    if not isinstance(programs, dict) or not all(
            isinstance(p, dict) and isinstance(p.get("file"), str)
            and isinstance(p.get("text"), str) for p in programs.values()):
        raise ReplayError(f"{log.with_suffix('.json')}: settings.programs should map each "
                          "level to its controller's {\"file\": name, \"text\": text}")
    return {level: (p["file"], p["text"]) for level, p in programs.items()}


def recorded_changes(log: Path, settings: dict[str, Any],
                      ) -> tuple[tuple[float, str, str, str], ...]:
    """The programs applied while the run went: (after time, level, file, text)."""
    changes = settings.get("program_changes") or []
    good = isinstance(changes, list) and all(
        isinstance(c, dict) and isinstance(c.get("after"), (int, float))
        and not isinstance(c.get("after"), bool) and all(
            isinstance(c.get(key), str) for key in ("level", "file", "text")) for c in changes)
    if not good:
        raise ReplayError(f"{log.with_suffix('.json')}: settings.program_changes should be a "
                          "list of {\"after\": seconds, \"level\", \"file\", \"text\"}")
    return tuple((float(c["after"]), c["level"], c["file"], c["text"]) for c in changes)


def recorded_goal(log: Path, settings: dict[str, Any],
                   result: dict[str, Any] | None) -> Goal | None:
    """The goal the run was made with; for a window's run whose goal was clicked after the
    session was made, the one its result names."""
    goal, key = settings.get("goal"), "settings.goal"
    ended = (result or {}).get("goal")
    if goal is None and isinstance(ended, dict):
        goal, key = [ended.get("x"), ended.get("y"), ended.get("heading")], "result.goal"
    if goal is None:
        return None
    numbers = isinstance(goal, list) and len(goal) in (2, 3) and all(
        (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v))
        or (i == 2 and v is None) for i, v in enumerate(goal))
    if not numbers:
        raise ReplayError(f"{log.with_suffix('.json')}: {key} should be [x, y] or "
                          f"[x, y, heading] (mm, mm, degrees or null), got {goal!r}")
    return Goal(float(goal[0]), float(goal[1]),
                None if len(goal) < 3 or goal[2] is None else float(goal[2]))

