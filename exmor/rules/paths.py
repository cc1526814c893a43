"""Tests that can never hold, and the rules they cut off, found by following every path.

Each path through the tree knows something about the inputs: the sensors' ranges (a raw
value is 0..1023, a distance is never negative, an angle lies within ±180°) and the tests
that held or failed on the way (the fourth part of `0: ir0<far; …; #1` leads to rule 1
only when `ir0>=far`). A test outside what is known can never hold there: the rule's
third part is never taken, and a rule only such parts lead to is never reached.

The analysis only ever says "never": a path it cannot follow precisely (several tests
that failed together, `!=`) is taken to allow anything. An input that is not a number
(NaN) fails every test on it but `!=`, so the fourth part of a rule is always reachable.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from exmor.language.names import NamedValues
from exmor.language.syntax import NameRef, Number
from exmor.language.vocabulary import CATEGORIES, VARIABLES
from exmor.rules.syntax import Jump, Rule, Test

MAX_STATES = 20000
"""Paths explored before giving up (a tree of a few dozen rules needs far fewer)."""

_RANGES: dict[str, tuple[float, float, str]] = {
    "ir": (0.0, math.inf, "sensor distances are never negative"),
    "light": (0.0, 1023.0, "ambient light values are 0..1023"),
    "raw": (0.0, 1023.0, "raw proximity values are 0..1023"),
    "rho": (0.0, math.inf, "the goal distance is never negative"),
    "angle": (-180.0, 180.0, "angles lie within -180..180 deg"),
}
"""What a variable of each category can read (v and phi: anything)."""

_NEGATED = {"<": ">=", "<=": ">", ">": "<=", ">=": "<", "=": "!=", "!=": "="}


@dataclass(frozen=True)
class _Because:
    """A test on the way that bounds a variable: `ir0<far` held (or failed) at rule 0."""

    test: str
    rule: int
    held: bool


@dataclass(frozen=True)
class _Bound:
    value: float
    strict: bool
    why: _Because | str  # a test on the way, or the variable's range in words


@dataclass(frozen=True)
class _Interval:
    low: _Bound
    high: _Bound
    nan: bool = False  # the input is not a number on this path

    def empty(self) -> bool:
        if self.low.value > self.high.value:
            return True
        return self.low.value == self.high.value and (self.low.strict or self.high.strict)


@dataclass(frozen=True)
class NeverHolds:
    """A test that fails on every path to its rule, and why."""

    rule: Rule
    test: Test
    reason: str


@dataclass(frozen=True)
class PathFacts:
    reached: frozenset[int]
    never: tuple[NeverHolds, ...]
    complete: bool  # False: too many paths, nothing may be concluded


def test_text(test: Test, names: NamedValues) -> str:
    """`ir0<far` as written, with the number of a named value: `ir0<far (60 mm)`."""
    value = test.value
    written = value.text if isinstance(value, Number) else value.word
    text = f"`{test.variable}{test.op}{written}`"
    number = _limit(test, names)
    if isinstance(value, NameRef) and number is not None:
        unit = CATEGORIES[VARIABLES[test.variable].category].unit
        text += f" ({number:g}{' ' + unit if unit else ''})"
    return text


def _limit(test: Test, names: NamedValues) -> float | None:
    if isinstance(test.value, Number):
        return test.value.value
    return names.get(VARIABLES[test.variable].category, test.value.word)


def _start(variable: str) -> _Interval:
    low, high, why = _RANGES.get(VARIABLES[variable].category,
                                 (-math.inf, math.inf, "range"))
    return _Interval(_Bound(low, False, why), _Bound(high, False, why))


def _constrain(interval: _Interval, op: str, limit: float, why: _Because
               ) -> tuple[_Interval | None, _Bound | None]:
    """The interval where `x op limit` also holds; (None, the bound in the way) when the
    test cannot hold there."""
    if interval.nan:
        return (interval, None) if op == "!=" else (None, None)
    low, high = interval.low, interval.high
    if op in ("<", "<=", "="):
        strict = op == "<"
        if limit < high.value or (limit == high.value and strict and not high.strict):
            high = _Bound(limit, strict, why)
    if op in (">", ">=", "="):
        strict = op == ">"
        if limit > low.value or (limit == low.value and strict and not low.strict):
            low = _Bound(limit, strict, why)
    result = _Interval(low, high)
    if not result.empty():
        return result, None
    return None, interval.high if high is interval.high else interval.low


def _sensor_ranges(sensor_max: float) -> dict[str, _Interval]:
    """The raw and light variables' ranges on a robot whose readings go up to
    `sensor_max` (none when it is a Khepera's 1023: `_RANGES` says that already)."""
    if sensor_max == _RANGES["raw"][1]:
        return {}
    words = {"raw": "raw proximity values", "light": "ambient light values"}
    return {name: _Interval(_Bound(0.0, False, f"{words[v.category]} are 0..{sensor_max:g}"),
                            _Bound(float(sensor_max), False,
                                   f"{words[v.category]} are 0..{sensor_max:g}"))
            for name, v in VARIABLES.items() if v.category in words}


def follow_paths(rules: Mapping[int, Rule], names: NamedValues, sensor_max: float = 1023.0
                 ) -> PathFacts:
    """Walk every path from the lowest rule; `rules` have no errors (all names bound).
    `sensor_max` is the robot's largest reading (1023 on a Khepera, 4095 on an e-puck)."""
    start = min(rules)
    reached: set[int] = set()
    then_ok: set[int] = set()
    first_failure: dict[int, tuple[Test, str]] = {}
    seen: set[tuple[int, tuple[tuple[str, _Interval], ...]]] = set()
    todo: list[tuple[int, dict[str, _Interval]]] = [(start, _sensor_ranges(sensor_max))]
    while todo:
        number, known = todo.pop()
        key = (number, tuple(sorted(known.items())))
        if key in seen:
            continue
        seen.add(key)
        if len(seen) > MAX_STATES:
            return PathFacts(frozenset(rules), (), False)
        reached.add(number)
        rule = rules[number]
        holding, failure = _all_hold(rule, known, names)
        if holding is not None:
            then_ok.add(number)
            _go(rule.then, holding, rules, todo)
        elif number not in first_failure and failure is not None:
            first_failure[number] = failure
        if rule.otherwise is not None:
            _go(rule.otherwise, _fails(rule, known, names), rules, todo)
    never = tuple(NeverHolds(rules[n], *first_failure[n]) for n in sorted(reached)
                  if n not in then_ok and n in first_failure)
    return PathFacts(frozenset(reached), never, True)


def _go(outcome: object, known: dict[str, _Interval], rules: Mapping[int, Rule],
        todo: list[tuple[int, dict[str, _Interval]]]) -> None:
    if isinstance(outcome, Jump) and outcome.target in rules:
        todo.append((outcome.target, known))


def _all_hold(rule: Rule, known: dict[str, _Interval], names: NamedValues
              ) -> tuple[dict[str, _Interval] | None, tuple[Test, str] | None]:
    """What is known when every test of `rule` holds, or the test that cannot, and why."""
    holding = dict(known)
    for test in rule.tests:
        limit = _limit(test, names)
        if limit is None:
            continue
        before = holding.get(test.variable) or _start(test.variable)
        after, blocking = _constrain(before, test.op, limit,
                                     _Because(test_text(test, names), rule.number, True))
        if after is None:
            return None, (test, _reason(blocking, rule))
        holding[test.variable] = after
    return holding, None


def _fails(rule: Rule, known: dict[str, _Interval], names: NamedValues
           ) -> dict[str, _Interval]:
    """What is known on the fourth part: the test failed (one test), else nothing more."""
    if len(rule.tests) != 1:
        return known
    test = rule.tests[0]
    limit = _limit(test, names)
    if limit is None:
        return known
    before = known.get(test.variable) or _start(test.variable)
    negated, _ = _constrain(before, _NEGATED[test.op], limit,
                            _Because(test_text(test, names), rule.number, False))
    failing = dict(known)
    # A test that holds for every number fails only on NaN: the input is not a number.
    failing[test.variable] = negated if negated is not None else _Interval(
        before.low, before.high, nan=True)
    return failing


def _reason(blocking: _Bound | None, rule: Rule) -> str:
    """Why a test cannot hold: the bound it runs into, in words."""
    if blocking is None:
        return "this rule is reached only when the input is not a number"
    why = blocking.why
    if isinstance(why, str):
        return why
    if why.rule == rule.number:
        return f"not together with {why.test}"
    return f"on the way here {why.test} {'held' if why.held else 'failed'} (rule {why.rule})"
