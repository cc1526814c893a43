"""Why a rule fired: the path through the tree for one set of inputs, test by test.

`Program.evaluate` runs every tick and returns only the rules it visited; this walks the
same path on the syntax tree and keeps every test with the value it met, so that a
student sees `ir2 = 38 < far (60)` rather than a rule number. It costs a few times an
evaluation and allocates, so it is meant for display rate (the GUI asks for the tick it
shows), never for the control loop.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from exmor.language.names import NamedValues
from exmor.language.syntax import NameRef, Number, Value
from exmor.language.vocabulary import VARIABLES
from exmor.rules.program import COMPARISONS, Program
from exmor.rules.syntax import Act, Jump, Outcome, Rule


def _shown(number: float) -> str:
    if math.isnan(number):
        return "not a number"
    if math.isinf(number):
        return "∞" if number > 0 else "-∞"
    return f"{round(number, 1):g}"


@dataclass(frozen=True)
class TestResult:
    """One test as it was decided: `ir2 = 38 < far (60)`."""

    variable: str
    op: str
    written: str  # the value as the rule writes it: `far` or `50`
    limit: float  # the number it stands for
    value: float  # what the input was
    held: bool

    def render(self) -> str:
        limit = self.written if self.written == _shown(self.limit) else \
            f"{self.written} ({_shown(self.limit)})"
        if self.held:
            return f"{self.variable} = {_shown(self.value)} {self.op} {limit}"
        return f"{self.variable} = {_shown(self.value)}, not {self.op} {limit}"


@dataclass(frozen=True)
class Step:
    """One rule on the path: its tests up to the first that failed, and where it led."""

    rule: int
    tests: tuple[TestResult, ...]
    held: bool
    outcome: str  # "#3", "v=0, phi=r_slow" or "silent"

    def render(self) -> str:
        return f"{self.rule}: {', '.join(t.render() for t in self.tests)} → {self.outcome}"


@dataclass(frozen=True)
class Explanation:
    """The path of one evaluation; `fired` and `visited` are those of `evaluate`."""

    steps: tuple[Step, ...]
    fired: int | None  # None when the tree was silent

    @property
    def visited(self) -> tuple[int, ...]:
        return tuple(step.rule for step in self.steps)

    def lines(self) -> list[str]:
        return [step.render() for step in self.steps]

    def render(self) -> str:
        return "\n".join(self.lines())


def explain(program: Program, inputs: Mapping[str, float]) -> Explanation:
    """Walk `program` on `inputs` as `evaluate` does and say why at every rule
    (MissingInputError-free: a missing input reads as not a number)."""
    names = program.names
    steps: list[Step] = []
    rule: Rule | None = program.rule(program.start)
    while rule is not None:
        results: list[TestResult] = []
        held = True
        for test in rule.tests:
            limit = _number(test.value, VARIABLES[test.variable].category, names)
            value = float(inputs.get(test.variable, math.nan))
            ok = COMPARISONS[test.op](value, limit)
            results.append(TestResult(test.variable, test.op, _written(test.value), limit,
                                      value, ok))
            if not ok:
                held = False
                break
        outcome = rule.then if held else rule.otherwise
        steps.append(Step(rule.number, tuple(results), held, _outcome_text(outcome)))
        if isinstance(outcome, Jump):
            rule = program.rule(outcome.target)
            continue
        fired = rule.number if isinstance(outcome, Act) else None
        return Explanation(tuple(steps), fired)
    raise AssertionError("unreachable: every walk ends at an outcome")


def _number(value: Value, category: str, names: NamedValues) -> float:
    if isinstance(value, Number):
        return value.value
    return names.value(category, value.word)


def _written(value: Value) -> str:
    return value.word if isinstance(value, NameRef) else value.text or f"{value.value:g}"


def _outcome_text(outcome: Outcome | None) -> str:
    if outcome is None:
        return "silent"
    if isinstance(outcome, Jump):
        return f"#{outcome.target}"
    return ", ".join(f"{a.output}={_written(a.value)}" for a in outcome.assignments)
