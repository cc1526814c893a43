"""A checked rule file made ready to run: one evaluation per control tick, with a trace.

The rules are compiled into nested tuples, with every named value replaced by its number and
every jump by a direct reference to the rule it leads to, so an evaluation is a short walk
with no look-ups but the inputs (a few microseconds). Named values are bound when the
program is built; `rebind` builds the same program with other values without reparsing
(the program slot does this when the named values change, so the next tick uses them).
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Iterable, Mapping
from typing import TYPE_CHECKING, Any, NamedTuple

from exmor.language.diagnostics import ERROR, Diagnostic, RulesError
from exmor.language.names import NamedValues
from exmor.language.program import MissingInputError
from exmor.language.syntax import NameRef, Number, Value
from exmor.language.vocabulary import CATEGORIES, VARIABLES
from exmor.rules.syntax import Act, Jump, Outcome, Rule, RulesFile

if TYPE_CHECKING:
    from exmor.rules.explain import Explanation

COMPARISONS: dict[str, Callable[[float, float], bool]] = {
    "<": operator.lt, ">": operator.gt, "<=": operator.le, ">=": operator.ge,
    "=": operator.eq, "!=": operator.ne,
}


class Decision(NamedTuple):
    """What one evaluation gave: the command, or silence, and the path it took."""

    v: float  # mm/s
    phi: float  # deg/s, positive turns right
    silent: bool  # True: this level proposes nothing this tick
    visited: tuple[int, ...]  # rule numbers in the order they were evaluated
    fired: int | None  # the rule whose outcome gave the command; None when silent


SILENCE = Decision(0.0, 0.0, True, (), None)
"""The decision of a slot with no program."""


# A compiled rule: (number, tests, outcome if the tests hold, outcome if not).
# A test: (variable, comparison, number). An outcome: (True, v, phi) to act,
# (False, next compiled rule, None) to jump, None to stay silent.
_Step = tuple[int, tuple[tuple[str, Callable[[float, float], bool], float], ...], Any, Any]


class Program:
    """An immutable, runnable rule program; build one with `exmor.rules.compile_rules`."""

    __slots__ = ("syntax", "names", "rules", "reads", "uses", "_first", "_by_number")

    def __init__(self, syntax: RulesFile, names: NamedValues) -> None:
        """Bind `syntax` (already checked: no errors) to `names`; RulesError if a name is
        missing from them."""
        self.syntax = syntax
        self.names = names
        self.rules: tuple[Rule, ...] = tuple(sorted(syntax.rules, key=lambda r: r.number))
        if not self.rules:
            raise ValueError("a program needs at least one rule")
        self._by_number = {rule.number: rule for rule in self.rules}
        self.reads: frozenset[str] = frozenset(
            test.variable for rule in self.rules for test in rule.tests)
        """The variables the program tests: the inputs each evaluation needs."""
        self.uses: frozenset[tuple[str, str]] = frozenset(_named_values(self.rules))
        """(category, word) of every named value the program uses."""
        self._first = self._compile()

    @property
    def source(self) -> str:
        return self.syntax.source

    @property
    def rule_count(self) -> int:
        return len(self.rules)

    @property
    def start(self) -> int:
        """The number of the rule where every evaluation starts (the lowest)."""
        return self.rules[0].number

    def rule(self, number: int) -> Rule:
        """The rule with this number (its `span.line` is its line in the file)."""
        return self._by_number[number]

    def rebind(self, names: NamedValues) -> Program:
        """The same rules with other named values (RulesError if one it uses is missing)."""
        return Program(self.syntax, names)

    def missing_inputs(self, available: Iterable[str]) -> frozenset[str]:
        """The variables the program reads that `available` lacks."""
        return self.reads - frozenset(available)

    def evaluate(self, inputs: Mapping[str, float]) -> Decision:
        """Walk the tree once: start at the lowest rule, follow jumps, stop at an outcome."""
        visited: list[int] = []
        step = self._first
        try:
            while True:
                number, tests, outcome, otherwise = step
                visited.append(number)
                for variable, compare, limit in tests:
                    if not compare(inputs[variable], limit):
                        outcome = otherwise
                        break
                if outcome is None:
                    return Decision(0.0, 0.0, True, tuple(visited), None)
                if outcome[0]:
                    return Decision(outcome[1], outcome[2], False, tuple(visited), number)
                step = outcome[1]
        except KeyError as missing:
            raise MissingInputError(
                f"rule {visited[-1]} reads `{missing.args[0]}`, but the inputs have no "
                f"`{missing.args[0]}` (check the program against its level first)") from None

    def explain(self, inputs: Mapping[str, float]) -> Explanation:
        """The path `evaluate` takes on `inputs`, with every test and the value it met
        (`ir2 = 38 < far (60)`). Slower than `evaluate`: for display, not for each tick."""
        from exmor.rules.explain import explain  # the explanation builds on this module
        return explain(self, inputs)

    # -- compiling -----------------------------------------------------------------------

    def _compile(self) -> _Step:
        problems: list[Diagnostic] = []
        steps: dict[int, _Step] = {}
        for rule in reversed(self.rules):  # jumps go forward: targets are built first
            tests = tuple(
                (t.variable, COMPARISONS[t.op],
                 self._number(t.value, VARIABLES[t.variable].category, problems))
                for t in rule.tests)
            steps[rule.number] = (rule.number, tests,
                                  self._outcome(rule.then, steps, problems),
                                  self._outcome(rule.otherwise, steps, problems))
        if problems:
            raise RulesError(problems)
        return steps[self.rules[0].number]

    def _outcome(self, outcome: Outcome | None, steps: dict[int, _Step],
                 problems: list[Diagnostic]) -> Any:
        if outcome is None:
            return None
        if isinstance(outcome, Jump):
            return (False, steps[outcome.target], None)
        assert isinstance(outcome, Act)
        command = {"v": 0.0, "phi": 0.0}
        for assignment in outcome.assignments:
            command[assignment.output] = self._number(assignment.value, assignment.output,
                                                      problems)
        return (True, command["v"], command["phi"])

    def _number(self, value: Value, category: str, problems: list[Diagnostic]) -> float:
        if isinstance(value, Number):
            return value.value
        found = self.names.get(category, value.word)
        if found is None:
            s = value.span
            problems.append(Diagnostic(
                self.syntax.source, s.line, s.col, s.end_col, ERROR,
                f"`{value.word}` is no longer a named {CATEGORIES[category].noun}",
                "the named values changed; define it again or change the rule", "name-gone"))
            return 0.0
        return found

    # -- value semantics -----------------------------------------------------------------

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Program):
            return NotImplemented
        return self.rules == other.rules and self.names == other.names

    def __hash__(self) -> int:
        return hash(self.rules)

    def __repr__(self) -> str:
        return f"<Program {self.source!r}: {len(self.rules)} rules, starts at {self.start}>"


def _named_values(rules: Iterable[Rule]) -> Iterable[tuple[str, str]]:
    for rule in rules:
        for test in rule.tests:
            if isinstance(test.value, NameRef):
                yield VARIABLES[test.variable].category, test.value.word
        for outcome in rule.outcomes():
            if isinstance(outcome, Act):
                for assignment in outcome.assignments:
                    if isinstance(assignment.value, NameRef):
                        yield assignment.output, assignment.value.word
