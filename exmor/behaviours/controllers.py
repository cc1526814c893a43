"""Controllers: what turns a level's inputs into a command (decision tree, later fuzzy).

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


class DecisionTreeController:
    """Runs the program in a ProgramSlot; the slot's program may be swapped between ticks
    (the GUI edits the rules while the robot runs) and the next `decide` uses the new one."""

    def __init__(self, slot: ProgramSlot, name: str = "rules") -> None:
        self.slot = slot
        self.name = name
        self.diagnostics: tuple[Diagnostic, ...] = ()
        """Warnings the rules had when loaded by `from_file` (errors raise instead)."""

    @classmethod
    def from_file(cls, path: str | os.PathLike[str], *, level: str,
                  names: NamedValues = DEFAULT_NAMES) -> DecisionTreeController:
        """Load and check a rule file for `level`; RulesError with every diagnostic when
        it has errors (warnings are kept in `diagnostics`)."""
        result = load_rules(path, names=names, level=level)
        if result.program is None:
            raise RulesError(result.diagnostics)
        controller = cls(ProgramSlot(result.program, names=names, level=level),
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
        return 0 if program is None else len(program.rules)

    def decide(self, inputs: Mapping[str, float]) -> ControlOutput | None:
        decision = self.slot.evaluate(inputs)
        if decision.silent:
            return None
        return ControlOutput(MotionCommand(decision.v, decision.phi), str(decision.fired),
                             tuple(str(number) for number in decision.visited))

    def __repr__(self) -> str:
        return f"<DecisionTreeController {self.name!r}: {self.rule_count} rules>"
