"""The decision-tree rule language: numbered rules a student writes, checked and run.

    0: rho<near; #1; #3
    1: alpha>pos_small; v=0, phi=r_fast; #2
    ...

Typical use (stdlib only, no Qt, no robot):

    result = compile_rules(text, "goal.rules", level="goal")
    for d in result.diagnostics: print(d)          # FILE:LINE:COL: error: ...
    decision = result.program.evaluate({"rho": 250, "alpha": 12, "beta": 0,
                                        "v": 0, "phi": 0})
    decision.v, decision.phi, decision.silent, decision.visited, decision.fired

The reference for students is docs/rules.md.
"""

from exmor.rules.compiler import CheckResult, compile_rules, load_rules, read_rules_text
from exmor.rules.diagnostics import (CODES, ERROR, WARNING, Diagnostic, RulesError,
                                     render_all, render_for_terminal)
from exmor.rules.formatter import format_program, format_rules
from exmor.rules.header import declared_level
from exmor.rules.names import DEFAULT_NAMES, DEFAULT_VALUES, NamedValues
from exmor.rules.names_file import NamesFileError, dump_names, load_names, parse_names, save_names
from exmor.rules.parser import parse
from exmor.rules.program import SILENCE, Decision, MissingInputError, Program
from exmor.rules.slot import ProgramSlot
from exmor.rules.vocabulary import (CATEGORIES, LEVELS_WITH_GOAL, VARIABLES,
                                    available_variables, level_variables)

__all__ = [
    "CATEGORIES", "CODES", "DEFAULT_NAMES", "DEFAULT_VALUES", "ERROR", "LEVELS_WITH_GOAL",
    "SILENCE", "VARIABLES", "WARNING", "CheckResult", "Decision", "Diagnostic",
    "MissingInputError", "NamedValues", "NamesFileError", "Program", "ProgramSlot",
    "RulesError", "available_variables", "compile_rules", "declared_level", "dump_names",
    "format_program",
    "format_rules", "level_variables", "load_names", "load_rules", "parse", "parse_names",
    "read_rules_text", "render_all", "render_for_terminal", "save_names",
]
