"""What a level can do beyond proposing a command, said by the level's type.

The session asks each level once, when it is built, which of these small protocols it
follows, instead of probing attributes by name every tick. A level declares an ability by
naming the protocol among its bases (`class ExploreLevel(SteersGoal, Finishes, ...)`), or
simply by having its members: the protocols are runtime-checkable, so a plugin's level
that has `finished` and `finish_outcome` ends the run like the built-in ones.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable, Sequence
from typing import Any, Generic, Protocol, runtime_checkable

from exmor.behaviours.levels import GoalLevel
from exmor.behaviours.percept import Pose


@runtime_checkable
class SteersGoal(Protocol):
    """A level that moves the goal level's goal (the exploration): the goal level's
    arrivals are then waypoints, not the end of the run."""

    goal_level: GoalLevel


@runtime_checkable
class Finishes(Protocol):
    """A level that ends the run itself: once `finished` says why, the run ends with
    `finish_outcome` (an `Outcome` value such as "explored" or "loop_closed")."""

    finished: str | None

    @property
    def finish_outcome(self) -> str: ...


@runtime_checkable
class Reports(Protocol):
    """A level whose report goes into the run's result under `report_key`."""

    report_key: str

    def report(self) -> dict[str, Any]: ...


@runtime_checkable
class Explores(Reports, Protocol):
    """A level that explores the arena: its report is completed by the session with the
    map's scores and, on the twin, the coverage of the reachable free area; `finish_time`
    stays None when the run was ended from outside (then the run's time is reported)."""

    finish_time: float | None


@runtime_checkable
class CorrectsPose(Protocol):
    """A level that finds the odometry ran on while the wheels slipped: the session
    resets the odometry to `pose_correction` and clears it."""

    pose_correction: Pose | None


@runtime_checkable
class Pictured(Protocol):
    """A level with a picture of its progress (the exploration's sectors and phase), for
    the window and the run log's sector log."""

    def picture_key(self) -> tuple[object, ...]:
        """Changes whenever `picture()` would; cheap enough to ask every tick."""
        ...

    def picture(self) -> Any: ...


@runtime_checkable
class Renamable(Protocol):
    """A program slot whose named values can be bound anew between two ticks."""

    def set_names(self, names: Any) -> list[Any]: ...


@runtime_checkable
class Slotted(Protocol):
    """A controller whose program lives in a slot (decision trees, fuzzy controllers)."""

    slot: Any


@runtime_checkable
class Driven(Protocol):
    """A level that delegates its decision to a controller."""

    controller: Any


@functools.lru_cache(maxsize=None)
def _members(ability: type) -> tuple[tuple[str, bool], ...]:
    """The members an ability asks for, its own and its abilities' (name, is a method)."""
    found: dict[str, bool] = {}
    for cls in ability.__mro__:
        if cls in (Protocol, Generic, object):
            continue
        for name in getattr(cls, "__annotations__", {}):
            found.setdefault(name, False)
        for name, value in vars(cls).items():
            if not name.startswith("_"):
                found.setdefault(name, callable(value))
    return tuple(found.items())


def has(obj: object, ability: type) -> bool:
    """Whether `obj` has `ability`: what `isinstance(obj, ability)` answers (for these
    runtime-checkable protocols: every member present, no method set to None), without
    typing's walk over the protocol's classes on every call."""
    if Protocol not in ability.__mro__:  # a plain class (GoalLevel)
        return isinstance(obj, ability)
    for name, is_method in _members(ability):
        if not hasattr(obj, name) or (is_method and getattr(obj, name) is None):
            return False
    return True


def first(levels: Iterable[object], ability: type) -> Any:
    """The lowest level with `ability`, or None."""
    return next((level for level in levels if has(level, ability)), None)


def every(levels: Iterable[object], ability: type) -> list[Any]:
    """The levels with `ability`, bottom to top."""
    return [level for level in levels if has(level, ability)]


def renamable_slots(levels: Sequence[object]) -> list[Renamable]:
    """The program slots of the levels' controllers (and of the goal level's escape
    follower) that take new named values; one controller may serve two levels, so each
    slot comes once."""
    controllers = [level.controller for level in levels if has(level, Driven)]
    controllers += [level.escape.follower for level in levels
                    if isinstance(level, GoalLevel) and level.escape is not None]
    slots: dict[int, Renamable] = {}
    for controller in controllers:
        slot = controller.slot if has(controller, Slotted) else None
        if has(slot, Renamable):
            slots[id(slot)] = slot
    return list(slots.values())
