"""The slot of a level that runs a decision tree: the shared slot, with the rule compiler
and one tick's evaluation (a decision tree keeps no state between ticks)."""

from __future__ import annotations

from collections.abc import Mapping

from exmor.language.slot import Slot
from exmor.rules.compiler import compile_rules
from exmor.rules.program import SILENCE, Decision


class ProgramSlot(Slot):
    """Holds a level's current decision tree; replaced whole, never edited in place."""

    _compile = staticmethod(compile_rules)

    def evaluate(self, inputs: Mapping[str, float]) -> Decision:
        """One tick with the current decision tree; silent when there is none."""
        program = self._current
        return SILENCE if program is None else program.evaluate(inputs)

    def replace(self, text: str, source: str = "<rules>"):
        return super().replace(text, source)
