"""The decision-tree rule language: numbered rules a student writes, checked and run.

    0: rho<near; #1; #3
    1: alpha>pos_small; v=0, phi=r_fast; #2
    ...

Typical use (stdlib and exmor.language only, no Qt, no robot):

    result = compile_rules(text, "goal.rules", level="goal")
    for d in result.diagnostics: print(d)          # FILE:LINE:COL: error: ...
    decision = result.program.evaluate({"rho": 250, "alpha": 12, "beta": 0,
                                        "v": 0, "phi": 0})
    decision.v, decision.phi, decision.silent, decision.visited, decision.fired

What the rules share with the fuzzy controllers (diagnostics, named values, the variables,
the slot) is in exmor.language. The reference for students is docs/rules.md.
"""

from exmor.rules.codes import CODES
from exmor.rules.compiler import compile_rules, load_rules
from exmor.rules.formatter import format_program, format_rules
from exmor.rules.parser import parse
from exmor.rules.program import SILENCE, Decision, Program
from exmor.rules.slot import ProgramSlot

__all__ = [
    "CODES", "SILENCE", "Decision", "Program", "ProgramSlot", "compile_rules",
    "format_program", "format_rules", "load_rules", "parse",
]
