"""The words every controller reads: variables, the categories of named values, and levels.

One table says, for every variable, what it measures, its unit and which category of named
values it is compared with; the checker, the names loader and the docs all read it, so a
rule means the same thing everywhere (on the robot and on the twin).
"""

from __future__ import annotations

from dataclasses import dataclass

SENSOR_COUNT = 8
"""A Khepera I has eight IR sensors: ir0..ir7, amb0..amb7, raw0..raw7."""


@dataclass(frozen=True)
class Category:
    """A kind of named value, e.g. sensor distances, with the unit its numbers are in."""

    key: str  # the table name in the options file: [names.<key>]
    noun: str  # "a sensor distance": used in messages
    plural: str
    unit: str  # "mm", "deg", "" (unitless)
    minimum: float | None = None
    maximum: float | None = None


CATEGORIES: dict[str, Category] = {
    c.key: c
    for c in (
        Category("ir", "sensor distance", "sensor distances", "mm", minimum=0.0),
        Category("light", "ambient light value", "ambient light values", "",
                 minimum=0.0, maximum=1023.0),
        Category("raw", "raw proximity value", "raw proximity values", "",
                 minimum=0.0, maximum=1023.0),
        Category("rho", "goal distance", "goal distances", "mm", minimum=0.0),
        Category("angle", "angle", "angles", "deg"),
        Category("v", "speed", "speeds", "mm/s"),
        Category("phi", "turn rate", "turn rates", "deg/s"),
    )
}


@dataclass(frozen=True)
class Variable:
    """Something a rule can test (and, for v and phi, set)."""

    name: str
    category: str  # key into CATEGORIES
    meaning: str  # "the distance sensor 3 (right 10°) sees": used in messages
    needs_goal: bool = False
    settable: bool = False


_SENSOR_PLACES = ("left 90°", "left 45°", "left 10°", "right 10°",
                  "right 45°", "right 90°", "right 170°", "left 170°")


def _build_variables() -> dict[str, Variable]:
    table: dict[str, Variable] = {}
    for i, place in enumerate(_SENSOR_PLACES):
        table[f"ir{i}"] = Variable(f"ir{i}", "ir", f"the distance sensor {i} ({place}) sees")
    for i, place in enumerate(_SENSOR_PLACES):
        table[f"amb{i}"] = Variable(f"amb{i}", "light",
                                    f"the ambient light at sensor {i} ({place})")
    for i, place in enumerate(_SENSOR_PLACES):
        table[f"raw{i}"] = Variable(f"raw{i}", "raw",
                                    f"the raw proximity value of sensor {i} ({place})")
    table["rho"] = Variable("rho", "rho", "the distance to the goal", needs_goal=True)
    table["alpha"] = Variable("alpha", "angle", "the bearing of the goal", needs_goal=True)
    table["beta"] = Variable("beta", "angle", "the turn still needed at the goal",
                             needs_goal=True)
    table["v"] = Variable("v", "v", "the forward speed", settable=True)
    table["phi"] = Variable("phi", "phi", "the turn rate", settable=True)
    return table


VARIABLES: dict[str, Variable] = _build_variables()
"""Every variable, in the order the docs list them."""

SENSOR_FAMILIES: dict[str, str] = {"ir": "sensors", "amb": "ambient light sensors",
                                   "raw": "raw proximity values"}
"""Prefixes of the numbered variables, for the message about e.g. `ir9`."""

OUTPUTS: tuple[str, ...] = ("v", "phi")
"""What an outcome sets, in canonical order."""

GOAL_VARIABLES: frozenset[str] = frozenset(n for n, v in VARIABLES.items() if v.needs_goal)

LEVELS_WITH_GOAL: dict[str, bool] = {
    "avoid": False, "forward": False, "map": False, "goal": True, "explore": True,
}
"""The movement levels (the paper's four plus exploration) and whether each has a goal."""


def available_variables(has_goal: bool) -> frozenset[str]:
    """The variables a level offers: all of them with a goal, all but rho/alpha/beta without."""
    if has_goal:
        return frozenset(VARIABLES)
    return frozenset(VARIABLES) - GOAL_VARIABLES


def level_variables(level: str) -> frozenset[str]:
    """The variables the named level offers; ValueError for an unknown level."""
    try:
        return available_variables(LEVELS_WITH_GOAL[level])
    except KeyError:
        known = ", ".join(LEVELS_WITH_GOAL)
        raise ValueError(f"unknown level {level!r}; the levels are {known}") from None
