"""The place a running level keeps its fuzzy controller, so the GUI can swap it between
two ticks: `exmor.rules.ProgramSlot`'s contract and code, with the FCL compiler.

The control loop reads `slot.current` every tick, on its own thread; the GUI thread calls
`replace` with new text or `set_names` with edited named values. A text with errors never
replaces the running controller, and named values that do not fit it (a name it uses is
gone, points come out of order) leave it as it was; the diagnostics say why.
"""

from __future__ import annotations

from collections.abc import Mapping

from exmor.fuzzy.compiler import compile_fcl
from exmor.rules.slot import ProgramSlot


class FuzzySlot(ProgramSlot):
    """Holds a level's current fuzzy controller; replaced whole, never edited in place."""

    _compile = staticmethod(compile_fcl)
    _noun = "controller"

    def replace(self, text: str, source: str = "<fcl>"):
        return super().replace(text, source)

    def evaluate(self, inputs: Mapping[str, float]):
        """Fuzzy controllers keep state between ticks (NC defaults): run them through
        `FuzzyController.decide`, not through the slot."""
        raise TypeError("evaluate a fuzzy controller through FuzzyController.decide")
