"""`FuzzyController`: runs the controller in a FuzzySlot as a level's Controller.

It satisfies `exmor.behaviours.controllers.Controller`, so any movement level runs it
in place of a decision tree. Silence follows the rule language: a fuzzy controller is
silent on a tick when no rule fires (every firing strength is 0), so the level proposes
nothing and subsumption goes on (an avoid controller lets the levels above drive when
nothing is near). When at least one rule fires it commands; an output that no firing rule
gives anything takes its DEFAULT (NC: the value it had last). `last_trace` keeps the
whole evaluation of the last tick (every rule's strength, DEFAULT used or not) for the GUI.
"""

from __future__ import annotations

from collections.abc import Mapping

from exmor.behaviours.command import MotionCommand
from exmor.behaviours.controllers import ControlOutput, SlotController
from exmor.fuzzy.compiler import load_fcl
from exmor.fuzzy.program import FuzzyTrace
from exmor.fuzzy.slot import FuzzySlot


class FuzzyController(SlotController):
    """A level's fuzzy controller; the slot's controller may be swapped between ticks."""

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
