"""Levels and controllers by name: the built-ins plus those other packages register.

A user's level or controller is a plain class in their own package, announced in its
`pyproject.toml` under an entry point group, as pytest and python-can plugins are:

    [project.entry-points."exmor.levels"]
    wander = "my_robot.wander:WanderLevel"

Once the package is installed (`pip install -e .`), `load_level("wander")` returns the
class. A plugin that fails to import is reported in one line naming the entry point and the
distribution it came from, so the student sees whose code broke, not a traceback.
"""

from __future__ import annotations

from importlib.metadata import EntryPoint, entry_points

from exmor.behaviours.controllers import DecisionTreeController
from exmor.behaviours.explore.following import FollowWallLevel
from exmor.behaviours.levels import AvoidLevel, ForwardLevel, GoalLevel, MapLevel

ENTRY_POINT_LEVELS = "exmor.levels"
ENTRY_POINT_CONTROLLERS = "exmor.controllers"

BUILTIN_LEVELS: dict[str, type] = {
    "avoid": AvoidLevel, "forward": ForwardLevel, "map": MapLevel, "goal": GoalLevel,
    "follow-wall": FollowWallLevel,  # wall following on its own: once round, then stop
}
BUILTIN_CONTROLLERS: dict[str, type] = {"rules": DecisionTreeController}

_KINDS = {ENTRY_POINT_LEVELS: ("level", "propose"),
          ENTRY_POINT_CONTROLLERS: ("controller", "decide")}


class PluginError(Exception):
    """A registered level or controller cannot be used; the message says which and why."""


def available_levels() -> dict[str, type]:
    """Every level class by name: the built-ins, then the registered ones.
    PluginError when a registered one cannot be loaded."""
    return _available(ENTRY_POINT_LEVELS, BUILTIN_LEVELS)


def available_controllers() -> dict[str, type]:
    """Every controller class by name: the built-ins, then the registered ones.
    PluginError when a registered one cannot be loaded."""
    return _available(ENTRY_POINT_CONTROLLERS, BUILTIN_CONTROLLERS)


def load_level(name: str) -> type:
    """The level class called `name`; ValueError listing the known names if there is none,
    PluginError if it is registered but cannot be loaded."""
    return _load(ENTRY_POINT_LEVELS, BUILTIN_LEVELS, name)


def load_controller(name: str) -> type:
    """The controller class called `name`; ValueError listing the known names if there is
    none, PluginError if it is registered but cannot be loaded."""
    return _load(ENTRY_POINT_CONTROLLERS, BUILTIN_CONTROLLERS, name)


def registered_names(group: str) -> tuple[str, ...]:
    """Names registered under an entry point group, without importing any of them."""
    return tuple(sorted({ep.name for ep in entry_points(group=group)}))


def _available(group: str, builtins: dict[str, type]) -> dict[str, type]:
    found = dict(builtins)
    for ep in sorted(entry_points(group=group), key=lambda e: e.name):
        if ep.name in builtins:
            raise PluginError(f"{_describe(ep, group)} takes the name of the built-in "
                              f"{_KINDS[group][0]} {ep.name!r}; register it under another name")
        found[ep.name] = _load_entry_point(ep, group)
    return found


def _load(group: str, builtins: dict[str, type], name: str) -> type:
    if name in builtins:
        return builtins[name]
    matching = [ep for ep in entry_points(group=group) if ep.name == name]
    if not matching:
        kind = _KINDS[group][0]
        known = ", ".join(sorted(set(builtins) | set(registered_names(group))))
        raise ValueError(f"there is no {kind} {name!r}; the {kind}s are {known}")
    if len({ep.value for ep in matching}) > 1:
        sources = "; ".join(_describe(ep, group) for ep in matching)
        raise PluginError(f"{name!r} is registered more than once: {sources}")
    return _load_entry_point(matching[0], group)


def _load_entry_point(ep: EntryPoint, group: str) -> type:
    kind, method = _KINDS[group]
    try:
        loaded = ep.load()
    except Exception as exc:
        raise PluginError(f"cannot load {_describe(ep, group)}: "
                          f"{type(exc).__name__}: {exc}") from None
    if not isinstance(loaded, type):
        raise PluginError(f"{_describe(ep, group)} gives {loaded!r}, but a {kind} must be a "
                          "class")
    if not callable(getattr(loaded, method, None)):
        raise PluginError(f"{_describe(ep, group)} gives the class {loaded.__qualname__}, "
                          f"which has no `{method}` method, so it is not a {kind}")
    return loaded


def _describe(ep: EntryPoint, group: str) -> str:
    dist = getattr(ep, "dist", None)
    if dist is None:
        source = "an unknown distribution"
    else:
        source = f"the distribution {dist.name} {dist.version}".rstrip()
    kind = _KINDS[group][0]
    return f"the {kind} {ep.name!r} ({ep.name} = {ep.value}, group {group}, from {source})"
