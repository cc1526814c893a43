"""Controllers: what turns a level's inputs into a command (decision tree or fuzzy).

A controller knows nothing of levels, so a student swaps the controller of a movement
level without touching the level, as the paper's option dialog allows. It gets the rule
variables as a mapping and returns a command with the trace of the rules that gave it, or
None to stay silent this tick.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol, runtime_checkable

from exmor.behaviours.command import MotionCommand
from exmor.rules import (DEFAULT_NAMES, Diagnostic, NamedValues, ProgramSlot, RulesError,
                         load_rules)


@dataclass(frozen=True)
class ControlOutput:
    """A controller's command and why: the rule that fired and the rules visited."""

    command: MotionCommand
    fired: str | None  # rule label: "3" for a decision tree, e.g. "R2" for fuzzy rules
    visited: tuple[str, ...]


@runtime_checkable
class Controller(Protocol):
    """Anything that decides a command from the rule variables."""

    name: str  # shown in the GUI and the log, e.g. the rule file's name
    reads: frozenset[str]  # the input variables it uses

    def decide(self, inputs: Mapping[str, float]) -> ControlOutput | None:
        """The command for this tick, or None to stay silent."""
        ...


class SlotController:
    """A controller whose program lives in a slot, so it may be swapped between ticks (the
    GUI edits it while the robot runs) and the next `decide` uses the new one.

    Subclasses name their language: the loader of a file (`_load`, returning a check
    result) and the slot that holds its programs (`_slot_class`).
    """

    _load = staticmethod(load_rules)
    _slot_class = ProgramSlot

    def __init__(self, slot: ProgramSlot, name: str = "rules") -> None:
        self.slot = slot
        self.name = name
        self.diagnostics: tuple[Diagnostic, ...] = ()
        """Warnings the file had when loaded by `from_file` (errors raise instead)."""

    @classmethod
    def from_file(cls, path: str | os.PathLike[str], *, level: str,
                  names: NamedValues = DEFAULT_NAMES):
        """Load and check a file for `level`; RulesError with every diagnostic when it has
        errors (warnings are kept in `diagnostics`)."""
        result = cls._load(path, names=names, level=level)
        if result.program is None:
            raise RulesError(result.diagnostics)
        controller = cls(cls._slot_class(result.program, names=names, level=level),
                         name=Path(path).name)
        controller.diagnostics = result.diagnostics
        return controller

    @property
    def reads(self) -> frozenset[str]:
        program = self.slot.current
        return frozenset() if program is None else program.reads

    @property
    def rule_count(self) -> int:
        program = self.slot.current
        return 0 if program is None else program.rule_count

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r}: {self.rule_count} rules>"


class DecisionTreeController(SlotController):
    """Runs the decision tree in a ProgramSlot."""

    def decide(self, inputs: Mapping[str, float]) -> ControlOutput | None:
        decision = self.slot.evaluate(inputs)
        if decision.silent:
            return None
        return ControlOutput(MotionCommand(decision.v, decision.phi), str(decision.fired),
                             tuple(str(number) for number in decision.visited))
