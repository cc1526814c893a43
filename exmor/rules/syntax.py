"""The syntax tree of a rule file, as written, with the position of every part.

Nodes compare equal when they mean the same rule: positions and the spelling of numbers
(`5.0` or `5`) do not take part in equality, so a formatted file parses to an equal tree.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from exmor.language.syntax import Span, Value, span_field


_span = span_field


@dataclass(frozen=True)
class Test:
    """`variable op value`, e.g. `ir0<far`."""

    variable: str
    op: str  # one of < > <= >= = !=
    value: Value
    variable_span: Span = _span()
    op_span: Span = _span()


@dataclass(frozen=True)
class Assignment:
    """`output=value` inside an outcome, e.g. `phi=r_fast`."""

    output: str
    value: Value
    output_span: Span = _span()


@dataclass(frozen=True)
class Jump:
    """`#N`: continue at rule N."""

    target: int
    span: Span = _span()


@dataclass(frozen=True, eq=False)
class Act:
    """Assignments: end the evaluation with this command (an output not set is 0).

    Equal whatever the order of the assignments: `v=0, phi=1` is `phi=1, v=0`.
    """

    assignments: tuple[Assignment, ...]
    span: Span = _span()

    def _key(self) -> tuple[Assignment, ...]:
        return tuple(sorted(self.assignments, key=lambda a: a.output))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Act):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


Outcome = Jump | Act


@dataclass(frozen=True)
class Rule:
    """`NUMBER: CONDITION; THEN [; OTHERWISE]`."""

    number: int
    tests: tuple[Test, ...]
    then: Outcome
    otherwise: Outcome | None = None
    comment: str | None = field(default=None, compare=False)  # trailing `//` text
    number_span: Span = _span()
    span: Span = _span()

    def outcomes(self) -> tuple[Outcome, ...]:
        return (self.then,) if self.otherwise is None else (self.then, self.otherwise)


@dataclass(frozen=True)
class Comment:
    """A line holding only a comment; the text is what follows `//`."""

    text: str
    line: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Blank:
    line: int = field(default=0, compare=False)


Item = Rule | Comment | Blank


@dataclass(frozen=True)
class RulesFile:
    """A whole file: its rules, comments and blank lines in file order."""

    source: str
    items: tuple[Item, ...]
    broken_numbers: frozenset[int] = field(default=frozenset(), compare=False)
    """Numbers of rules whose line had a syntax error (so jumps to them are not reported)."""
    line_count: int = field(default=0, compare=False)
    broken_lines: int = field(default=0, compare=False)
    """How many lines had a syntax error (and are missing from `items`)."""

    @property
    def rules(self) -> tuple[Rule, ...]:
        return tuple(item for item in self.items if isinstance(item, Rule))
