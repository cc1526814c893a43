"""Fuzzy controllers in an IEC 61131-7 FCL subset: text files loaded, checked and swapped
while the robot runs, exactly like rule files.

    result = load_fcl("examples/fuzzy/avoid.fcl", level="avoid")
    for d in result.diagnostics: print(d)            # FILE:LINE:COL: error: ...
    trace = result.program.evaluate(percept.inputs())
    trace.v, trace.phi, trace.silent, trace.fired, trace.by_rule()

    slot = FuzzySlot(result.program, level="avoid")   # what a running level keeps
    slot.replace(new_text, path)                      # between two ticks

The language (reading, checking, the engine, the writer, the slot) needs only the
standard library, numpy and exmor.language, like the rule language beside it; the level's
controller that runs it is `exmor.behaviours.controllers.FuzzyController`. scikit-fuzzy is
the reference the engine is tested against (`exmor.fuzzy.reference`, not imported here).
The reference for students is docs/fuzzy.md.
"""

from __future__ import annotations

from exmor.fuzzy.compiler import FuzzyCheckResult, compile_fcl, load_fcl
from exmor.fuzzy.engine import NonFiniteInputError
from exmor.fuzzy.formatter import format_fcl
from exmor.fuzzy.problems import FCL_CODES
from exmor.fuzzy.program import FuzzyProgram, FuzzyTrace
from exmor.fuzzy.slot import FuzzySlot

__all__ = [
    "FCL_CODES", "FuzzyCheckResult", "FuzzyProgram", "FuzzySlot", "FuzzyTrace",
    "NonFiniteInputError", "compile_fcl", "format_fcl", "load_fcl",
]
