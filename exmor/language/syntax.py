"""The parts of a syntax tree every controller language has: positions, numbers and names.

Nodes compare equal when they mean the same thing: positions and the spelling of numbers
(`5.0` or `5`) do not take part in equality, so a formatted file parses to an equal tree.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple, Union


class Span(NamedTuple):
    """Where a part sits: 1-based line, columns [col, end_col)."""

    line: int
    col: int
    end_col: int


NOWHERE = Span(0, 0, 0)


def span_field() -> Span:
    """A dataclass field for a position: it never counts for equality or repr, so a tree
    parsed from reformatted text equals the original."""
    return field(default=NOWHERE, compare=False, repr=False)


@dataclass(frozen=True)
class Number:
    value: float
    text: str = field(default="", compare=False)
    span: Span = span_field()


@dataclass(frozen=True)
class NameRef:
    """A named value such as `far`; its number depends on the variable it meets."""

    word: str
    span: Span = span_field()


Value = Union[Number, NameRef]
