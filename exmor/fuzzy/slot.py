"""The slot of a level that runs a fuzzy controller: the shared slot, with the FCL compiler.

The control loop reads `slot.current` every tick, on its own thread; the GUI thread calls
`replace` with new text or `set_names` with edited named values. A text with errors never
replaces the running controller, and named values that do not fit it (a name it uses is
gone, points come out of order) leave it as it was; the diagnostics say why. A fuzzy
controller keeps state between ticks (NC defaults), so its controller evaluates it, not
the slot.
"""

from __future__ import annotations

from exmor.fuzzy.compiler import compile_fcl
from exmor.language.slot import Slot


class FuzzySlot(Slot):
    """Holds a level's current fuzzy controller; replaced whole, never edited in place."""

    _compile = staticmethod(compile_fcl)
    _noun = "controller"

    def replace(self, text: str, source: str = "<fcl>"):
        return super().replace(text, source)
