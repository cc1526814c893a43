"""Named values that contradict their own words: `near` farther than `close`, a `slow`
faster than `fast`, an `l_` turn to the right.

The words promise an order (docs/rules.md, section 4): sensor distances grow touching <
near < close < far, speeds stop < slow < fast, turn rates l_fast < l_slow < straight <
r_slow < r_fast, and so on. A value may be changed in an options file or the option
dialog; one that breaks the order still works (the file runs), but a rule such as
`ir0<near` then no longer means what it says, so every place that shows named values
warns about it: `exmor check`, the rule editor, the option dialog.
"""

from __future__ import annotations

from dataclasses import dataclass

from exmor.language.names import NamedValues
from exmor.language.vocabulary import CATEGORIES

ORDERS: dict[str, tuple[str, ...]] = {
    "ir": ("touching", "near", "close", "far"),
    "light": ("bright", "dim", "dark"),
    "raw": ("weak", "strong", "saturated"),
    "rho": ("arrived", "near", "far"),
    "angle": ("neg_big", "neg_small", "zero", "pos_small", "pos_big"),
    "v": ("stop", "slow", "fast"),
    "phi": ("l_fast", "l_slow", "straight", "r_slow", "r_fast"),
}
"""Each category's built-in words from the smallest number to the largest."""

ZERO_WORDS: dict[str, str] = {"angle": "zero", "v": "stop", "phi": "straight"}
"""Words that mean 0 by what they say."""

SIGNED_PREFIXES: dict[str, tuple[tuple[str, int, str], ...]] = {
    "angle": (("pos_", 1, "to the right"), ("neg_", -1, "to the left")),
    "phi": (("r_", 1, "turns right"), ("l_", -1, "turns left")),
}
"""Prefixes whose sign the words promise (angles and turns are positive to the right)."""


@dataclass(frozen=True)
class NameContradiction:
    """Named values of one category that contradict what their words say."""

    category: str
    names: tuple[str, ...]  # the names involved, the one to look at first
    message: str  # what the values are: "`near` is 80 mm but `close` is 50 mm"
    promise: str  # what the words say: "sensor distances should grow near < close"

    def render(self) -> str:
        return f"names.{self.category}: {self.message} ({self.promise})"


def _number(category: str, value: float) -> str:
    unit = CATEGORIES[category].unit
    return f"{value:g} {unit}" if unit else f"{value:g}"


def name_contradictions(names: NamedValues) -> list[NameContradiction]:
    """Every contradiction in `names`, category by category (none for the defaults)."""
    found: list[NameContradiction] = []
    for category, order in ORDERS.items():
        table = names.table(category)
        present = [name for name in order if name in table]
        chain = " < ".join(present)
        plural = CATEGORIES[category].plural
        for low, high in zip(present, present[1:]):
            if table[low] >= table[high]:
                found.append(NameContradiction(
                    category, (low, high),
                    f"`{low}` is {_number(category, table[low])} but `{high}` is "
                    f"{_number(category, table[high])}", f"{plural} should grow {chain}"))
        zero = ZERO_WORDS.get(category)
        if zero is not None and table.get(zero, 0.0) != 0.0:
            found.append(NameContradiction(
                category, (zero,),
                f"`{zero}` is {_number(category, table[zero])}", "the word means 0"))
        for prefix, sign, meaning in SIGNED_PREFIXES.get(category, ()):
            for name, value in table.items():
                if name.startswith(prefix) and name not in order and value * sign <= 0:
                    wanted = "positive" if sign > 0 else "negative"
                    found.append(NameContradiction(
                        category, (name,),
                        f"`{name}` is {_number(category, value)}",
                        f"a name starting with `{prefix}` {meaning}: a {wanted} number"))
    return found
