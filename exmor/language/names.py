"""Named values: the words (`close`, `fast`, `r_slow` …) that rules use instead of numbers.

Each word lives in a category with a unit; the same word may mean different numbers in
different categories (`near` is 30 mm for a sensor and 100 mm for the goal). A word in a
rule is looked up in the category of the variable it is compared with or assigned to.

`NamedValues` is immutable: editing returns a new object, so a running program never sees
a half-edited set, and "copying" is sharing. A GUI dialog edits one with `with_value` and
hands the result to the program slot, which re-binds the running program at once.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Mapping
from types import MappingProxyType
from typing import Any

from exmor.language.vocabulary import CATEGORIES, VARIABLES

NAME_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")

DEFAULT_VALUES: dict[str, dict[str, float]] = {
    # Khepera I IR sees to about 60 mm; nothing seen reads as infinitely far.
    "ir": {"touching": 15, "near": 30, "close": 50, "far": 60},
    # Ambient light, as the Khepera reads it: larger in the dark, smaller in bright light.
    "light": {"bright": 100, "dim": 300, "dark": 450},
    # Raw proximity: 0..1023, larger is closer.
    "raw": {"weak": 100, "strong": 500, "saturated": 1000},
    "rho": {"arrived": 10, "near": 100, "far": 300},
    "angle": {"zero": 0, "pos_small": 5, "neg_small": -5, "pos_big": 45, "neg_big": -45},
    # 1 speed unit = 8.33 mm/s; about 160 mm/s is a practical maximum.
    "v": {"stop": 0, "slow": 40, "fast": 100},
    # Positive turns right: r_* > 0, l_* < 0.
    "phi": {"straight": 0, "l_slow": -30, "r_slow": 30, "l_fast": -90, "r_fast": 90},
}
"""The values that ship with ExmoR (the paper's example: `close` is 50 mm)."""


def name_problem(category: str, name: str, value: Any) -> str | None:
    """Why (category, name, value) cannot be a named value, or None when it can."""
    if category not in CATEGORIES:
        return f"there is no category {category!r}; the categories are {', '.join(CATEGORIES)}"
    if not isinstance(name, str) or not NAME_PATTERN.match(name):
        return (f"`{name}` cannot be a name: use letters, digits and `_`, "
                "starting with a letter or `_`")
    if name in VARIABLES:
        return f"`{name}` is a variable, so it cannot also be a named value"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return "the value must be a number"
    if not math.isfinite(value):
        return "the value must be a finite number"
    cat = CATEGORIES[category]
    unit = f" {cat.unit}" if cat.unit else ""
    if cat.minimum is not None and value < cat.minimum:
        return f"{cat.plural} cannot be below {cat.minimum:g}{unit}"
    if cat.maximum is not None and value > cat.maximum:
        return f"{cat.plural} cannot be above {cat.maximum:g}{unit}"
    return None


class NamedValues:
    """An immutable set of named values by category (every category is always present)."""

    __slots__ = ("_tables", "_hash")

    def __init__(self, tables: Mapping[str, Mapping[str, float]] | None = None) -> None:
        """Build from {category: {name: value}}; ValueError names the first bad entry."""
        built: dict[str, dict[str, float]] = {key: {} for key in CATEGORIES}
        for category, table in (tables or {}).items():
            if category not in CATEGORIES:
                raise ValueError(name_problem(category, "x", 0))
            for name, value in table.items():
                problem = name_problem(category, name, value)
                if problem:
                    raise ValueError(f"names.{category}.{name}: {problem}")
                built[category][name] = float(value)
        self._tables = MappingProxyType({k: MappingProxyType(v) for k, v in built.items()})
        self._hash: int | None = None

    # -- reading -------------------------------------------------------------------------

    def get(self, category: str, name: str) -> float | None:
        table = self._tables.get(category)
        return None if table is None else table.get(name)

    def value(self, category: str, name: str) -> float:
        """The number `name` means in `category`; KeyError when it means nothing there."""
        found = self.get(category, name)
        if found is None:
            raise KeyError(f"{name!r} is not a named value in category {category!r}")
        return found

    def table(self, category: str) -> Mapping[str, float]:
        """One category's names and values (read-only)."""
        return self._tables[category]

    def names(self, category: str) -> tuple[str, ...]:
        return tuple(self._tables[category])

    @property
    def categories(self) -> tuple[str, ...]:
        return tuple(self._tables)

    def categories_of(self, name: str) -> tuple[str, ...]:
        """The categories in which `name` is defined (often one, sometimes several)."""
        return tuple(key for key, table in self._tables.items() if name in table)

    def all_names(self) -> tuple[str, ...]:
        seen: dict[str, None] = {}
        for table in self._tables.values():
            seen.update(dict.fromkeys(table))
        return tuple(seen)

    def items(self) -> Iterator[tuple[str, str, float]]:
        """(category, name, value) for every named value."""
        for category, table in self._tables.items():
            for name, value in table.items():
                yield category, name, value

    def as_dict(self) -> dict[str, dict[str, float]]:
        """A plain, mutable copy: {category: {name: value}}."""
        return {key: dict(table) for key, table in self._tables.items()}

    # -- editing (each returns a new object) ---------------------------------------------

    def with_value(self, category: str, name: str, value: float) -> NamedValues:
        """A copy in which `name` means `value` in `category` (added if it is new)."""
        problem = name_problem(category, name, value)
        if problem:
            raise ValueError(problem)
        tables = self.as_dict()
        tables[category][name] = float(value)
        return NamedValues(tables)

    def without(self, category: str, name: str) -> NamedValues:
        """A copy without `name` in `category` (KeyError if it is not there)."""
        tables = self.as_dict()
        del tables[category][name]
        return NamedValues(tables)

    def merged(self, changes: Mapping[str, Mapping[str, float]]) -> NamedValues:
        """A copy with the given values set (added or changed)."""
        tables = self.as_dict()
        for category, table in changes.items():
            if category not in tables:
                raise ValueError(name_problem(category, "x", 0))
            tables[category].update(table)
        return NamedValues(tables)

    # -- value semantics -----------------------------------------------------------------

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, NamedValues):
            return NotImplemented
        return self is other or self.as_dict() == other.as_dict()

    def __hash__(self) -> int:
        if self._hash is None:
            self._hash = hash(frozenset(self.items()))
        return self._hash

    def __copy__(self) -> NamedValues:
        return self  # immutable: a copy may be the same object

    def __deepcopy__(self, memo: dict[int, Any]) -> NamedValues:
        return self

    def __reduce__(self) -> tuple[type[NamedValues], tuple[dict[str, dict[str, float]]]]:
        return (NamedValues, (self.as_dict(),))

    def __repr__(self) -> str:
        count = sum(1 for _ in self.items())
        return f"<NamedValues: {count} names in {len(self._tables)} categories>"


DEFAULT_NAMES = NamedValues(DEFAULT_VALUES)
"""The named values ExmoR starts with."""
