"""The syntax tree of an FCL file, as written, with the position of every part.

Nodes compare equal when they mean the same controller: positions and the spelling of
numbers (`5.0` or `5`) do not take part in equality, so a formatted file parses to an equal
tree. Blocks and statements keep their order in the file, so the writer can keep comments
where they were.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

from exmor.language.syntax import NOWHERE, NameRef, Number, Span, Value, span_field

__all__ = ["NOWHERE", "NameRef", "Number", "Span", "Value"]  # shared nodes FCL uses

_span = span_field


@dataclass(frozen=True)
class Name:
    """A word the user chose: a variable, a term, a block's name."""

    text: str
    span: Span = _span()




@dataclass(frozen=True)
class Declaration:
    """`name : REAL;` in VAR_INPUT or VAR_OUTPUT."""

    name: Name
    span: Span = _span()  # the whole statement


@dataclass(frozen=True)
class VarBlock:
    kind: str  # "VAR_INPUT" or "VAR_OUTPUT"
    declarations: tuple[Declaration, ...]
    span: Span = _span()  # the VAR_… keyword
    end_line: int = field(default=0, compare=False, repr=False)


@dataclass(frozen=True)
class Aggregate:
    """ExmoR's extension: `left := MIN(ir0, ir1, ir2);` (or MAX, or one variable)."""

    name: Name
    function: str | None  # "MIN", "MAX", or None for `name := variable;`
    arguments: tuple[Name, ...]
    span: Span = _span()


@dataclass(frozen=True)
class AggregateBlock:
    aggregates: tuple[Aggregate, ...]
    span: Span = _span()
    end_line: int = field(default=0, compare=False, repr=False)


@dataclass(frozen=True)
class Point:
    x: Value
    mu: Number
    span: Span = _span()


@dataclass(frozen=True)
class Shorthand:
    """A membership function by name and numbers, as FCL files written for jFuzzyLogic
    give them: `TRIAN 0 25 50`, `GAUSS 40 10` (the kinds are in shapes.py)."""

    kind: str  # TRIAN, TRAPE, GAUSS, GBELL, SIGM
    parameters: tuple[Value, ...]
    span: Span = _span()  # the kind's word


@dataclass(frozen=True)
class Term:
    """`TERM name := (x, mu) …;`, `TERM name := value;` (a singleton) or
    `TERM name := TRIAN a b c;` (a shorthand)."""

    name: Name
    points: tuple[Point, ...] | None
    singleton: Value | None
    span: Span = _span()
    shorthand: Shorthand | None = None

    @property
    def is_singleton(self) -> bool:
        return self.singleton is not None


@dataclass(frozen=True)
class Range:
    low: Value
    high: Value
    span: Span = _span()


@dataclass(frozen=True)
class Method:
    name: str  # COG, COGS, COA, LM, RM
    span: Span = _span()


@dataclass(frozen=True)
class Default:
    value: Value | None  # None: NC (no change)
    span: Span = _span()


Setting = Union[Term, Range, Method, Default]


@dataclass(frozen=True)
class VariableBlock:
    """FUZZIFY (an input's terms) or DEFUZZIFY (an output's terms and method)."""

    kind: str  # "FUZZIFY" or "DEFUZZIFY"
    variable: Name
    settings: tuple[Setting, ...]
    span: Span = _span()
    end_line: int = field(default=0, compare=False, repr=False)

    @property
    def terms(self) -> tuple[Term, ...]:
        return tuple(s for s in self.settings if isinstance(s, Term))

    def first(self, kind: type) -> Setting | None:
        return next((s for s in self.settings if isinstance(s, kind)), None)


@dataclass(frozen=True)
class Is:
    """`variable IS term`, or `variable IS NOT term`."""

    variable: Name
    term: Name
    negated: bool = False


@dataclass(frozen=True)
class Not:
    operand: Condition


@dataclass(frozen=True)
class And:
    left: Condition
    right: Condition


@dataclass(frozen=True)
class Or:
    left: Condition
    right: Condition


Condition = Union[Is, Not, And, Or]


@dataclass(frozen=True)
class Conclusion:
    variable: Name
    term: Name


@dataclass(frozen=True)
class Rule:
    number: int
    condition: Condition
    conclusions: tuple[Conclusion, ...]
    weight: Number | None = None
    span: Span = _span()  # the `RULE n` part
    end_line: int = field(default=0, compare=False, repr=False)

    @property
    def label(self) -> str:
        """How the trace names the rule: `R3` for `RULE 3`."""
        return f"R{self.number}"


@dataclass(frozen=True)
class Operator:
    """`AND : MIN;`, `OR : MAX;`, `ACT : MIN;` or `ACCU : MAX;`."""

    operator: str  # AND, OR, ACT, ACCU
    algorithm: str  # MIN, PROD, MAX, ASUM, BSUM
    span: Span = _span()


@dataclass(frozen=True)
class RuleBlock:
    name: Name | None
    items: tuple[Operator | Rule, ...]
    span: Span = _span()
    end_line: int = field(default=0, compare=False, repr=False)

    @property
    def rules(self) -> tuple[Rule, ...]:
        return tuple(i for i in self.items if isinstance(i, Rule))

    @property
    def operators(self) -> tuple[Operator, ...]:
        return tuple(i for i in self.items if isinstance(i, Operator))


Block = Union[VarBlock, AggregateBlock, VariableBlock, RuleBlock]


@dataclass(frozen=True)
class FclFile:
    """One function block: its name and its blocks in file order."""

    source: str = field(compare=False)
    name: Name | None = None
    blocks: tuple[Block, ...] = ()
    span: Span = _span()  # the FUNCTION_BLOCK keyword
    end_line: int = field(default=0, compare=False, repr=False)

    def of_kind(self, kind: type) -> tuple:
        return tuple(b for b in self.blocks if isinstance(b, kind))

    def variable_blocks(self, kind: str) -> tuple[VariableBlock, ...]:
        return tuple(b for b in self.blocks if isinstance(b, VariableBlock) and b.kind == kind)

    def declarations(self, kind: str) -> tuple[Declaration, ...]:
        return tuple(d for b in self.blocks if isinstance(b, VarBlock) and b.kind == kind
                     for d in b.declarations)

    @property
    def aggregates(self) -> tuple[Aggregate, ...]:
        return tuple(a for b in self.of_kind(AggregateBlock) for a in b.aggregates)

    @property
    def rule_block(self) -> RuleBlock | None:
        blocks = self.of_kind(RuleBlock)
        return blocks[0] if blocks else None

    @property
    def rules(self) -> tuple[Rule, ...]:
        block = self.rule_block
        return () if block is None else block.rules
