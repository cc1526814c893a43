"""What a compiled controller program (a decision tree, a fuzzy controller) offers the
slot that keeps it, whatever its language."""

from __future__ import annotations

from collections.abc import Collection
from typing import Protocol

from exmor.language.names import NamedValues


class MissingInputError(LookupError):
    """An evaluation was given inputs without a variable the program reads."""


class CompiledProgram(Protocol):
    """An immutable program bound to named values; `rebind` makes the same program with
    other values (RulesError when a name it uses is gone)."""

    source: str
    names: NamedValues
    reads: frozenset[str]

    def missing_inputs(self, available: Collection[str]) -> frozenset[str]: ...

    def rebind(self, names: NamedValues) -> CompiledProgram: ...
