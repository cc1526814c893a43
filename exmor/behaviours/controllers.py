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
from functools import lru_cache
from pathlib import Path
from typing import Protocol, runtime_checkable

from exmor.behaviours.command import MotionCommand
from exmor.fuzzy import FuzzySlot, FuzzyTrace, load_fcl
from exmor.language import DEFAULT_NAMES, Diagnostic, NamedValues, RulesError, Slot
from exmor.quick_init import quick_init
from exmor.rules import ProgramSlot, load_rules


@quick_init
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
    _slot_class: type[Slot] = ProgramSlot

    def __init__(self, slot: Slot, name: str = "rules") -> None:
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


@lru_cache(maxsize=4096)
def _rule_names(visited: tuple[int, ...]) -> tuple[str, ...]:
    """The rule numbers of a path as the names a proposal carries ("0", "1"): a tree has
    few paths, and every tick takes one."""
    return tuple(map(str, visited))


class DecisionTreeController(SlotController):
    """Runs the decision tree in a ProgramSlot."""

    def decide(self, inputs: Mapping[str, float]) -> ControlOutput | None:
        decision = self.slot.evaluate(inputs)
        if decision.silent:
            return None
        return ControlOutput(MotionCommand(decision.v, decision.phi), str(decision.fired),
                             _rule_names(decision.visited))


class FuzzyController(SlotController):
    """Runs the fuzzy controller in a FuzzySlot; the slot's controller may be swapped
    between ticks.

    Silence follows the rule language: a fuzzy controller is silent on a tick when no rule
    fires (every firing strength is 0), so the level proposes nothing and subsumption goes
    on. When at least one rule fires it commands; an output that no firing rule gives
    anything takes its DEFAULT (NC: the value it had last). `last_trace` keeps the whole
    evaluation of the last tick (every rule's strength, DEFAULT used or not) for the GUI.
    """

    _load = staticmethod(load_fcl)
    _slot_class = FuzzySlot

    def __init__(self, slot: FuzzySlot, name: str = "fuzzy") -> None:
        super().__init__(slot, name)
        self.last_trace: FuzzyTrace | None = None
        """The evaluation of the last tick (None before the first, or with no controller)."""
        self._previous: dict[str, float] = {}

    def decide(self, inputs: Mapping[str, float]) -> ControlOutput | None:
        """This tick's command, or None when no rule fires (or there is no controller).
        Raises MissingInputError or NonFiniteInputError for inputs it cannot use."""
        program = self.slot.current
        if program is None:
            self.last_trace = None
            return None
        trace = program.evaluate(inputs, self._previous)
        self.last_trace = trace
        if trace.silent:
            return None
        self._previous = {"v": trace.v, "phi": trace.phi}
        return ControlOutput(MotionCommand(trace.v, trace.phi), trace.fired, trace.visited)
