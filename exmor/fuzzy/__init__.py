"""Fuzzy controllers in an IEC 61131-7 FCL subset: text files loaded, checked and swapped
while the robot runs, exactly like rule files.

    result = load_fcl("examples/fuzzy/avoid.fcl", level="avoid")
    for d in result.diagnostics: print(d)            # FILE:LINE:COL: error: ...
    trace = result.program.evaluate(percept.inputs())
    trace.v, trace.phi, trace.silent, trace.fired, trace.by_rule()

    controller = FuzzyController.from_file(path, level="avoid")   # a level's Controller
    controller.slot.replace(new_text, path)                       # between two ticks

The language (reading, checking, the engine, the writer, the slot) needs only the
standard library, numpy and exmor.rules; `FuzzyController` and the `integration` helpers
also need exmor.behaviours' command types, so they are loaded when first asked for, and
`import exmor.fuzzy.compiler` (as `exmor check` does) never loads the behaviours.
scikit-fuzzy is the reference the engine is tested against (`exmor.fuzzy.reference`,
not imported here). The reference for students is docs/fuzzy.md.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

from exmor.fuzzy.compiler import FuzzyCheckResult, compile_fcl, load_fcl
from exmor.fuzzy.engine import NonFiniteInputError
from exmor.fuzzy.formatter import format_fcl
from exmor.fuzzy.problems import FCL_CODES
from exmor.fuzzy.program import FuzzyProgram, FuzzyTrace
from exmor.fuzzy.slot import FuzzySlot

_LAZY = {"FuzzyController": "exmor.fuzzy.controller",
         "controller_from_file": "exmor.fuzzy.integration",
         "check_fcl_file": "exmor.fuzzy.integration",
         "is_fcl": "exmor.fuzzy.integration"}

__all__ = [
    "FCL_CODES", "FuzzyCheckResult", "FuzzyController", "FuzzyProgram", "FuzzySlot",
    "FuzzyTrace", "NonFiniteInputError", "check_fcl_file", "compile_fcl",
    "controller_from_file", "format_fcl", "is_fcl", "load_fcl",
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'exmor.fuzzy' has no attribute {name!r}")
