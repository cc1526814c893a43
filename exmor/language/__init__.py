"""What every controller language of ExmoR stands on: the rule files (exmor.rules) and
the fuzzy controllers (exmor.fuzzy) alike.

    positions and shared tree nodes   syntax: Span, Number, NameRef
    problems and how they show        diagnostics: Diagnostic, RulesError, render_all
    the words a controller reads      vocabulary: VARIABLES, CATEGORIES, LEVELS_WITH_GOAL
    named values and their file       names, names_file, name_order
    what the wheels drive             limits: OutputLimits
    a file as text                    text: read_controller_text, split_lines, format_number
    compiling and swapping            result: CheckResult; program; slot: Slot

The two languages are peers: each imports this package, neither imports the other, and
the registry of languages (exmor.language_registry) pairs each with its file suffix.
"""

from exmor.language.diagnostics import (ERROR, WARNING, Diagnostic, RulesError, render_all,
                                        render_for_terminal)
from exmor.language.header import declared_level
from exmor.language.limits import DEFAULT_LIMITS, OutputLimits
from exmor.language.names import DEFAULT_NAMES, DEFAULT_VALUES, NamedValues
from exmor.language.names_file import (NamesFileError, dump_names, load_names, parse_names,
                                       save_names)
from exmor.language.program import MissingInputError
from exmor.language.result import CheckResult
from exmor.language.slot import Slot
from exmor.language.text import read_controller_text, split_lines
from exmor.language.vocabulary import (CATEGORIES, LEVELS_WITH_GOAL, VARIABLES,
                                       available_variables, level_variables)

__all__ = [
    "CATEGORIES", "DEFAULT_LIMITS", "DEFAULT_NAMES", "DEFAULT_VALUES", "ERROR",
    "LEVELS_WITH_GOAL", "VARIABLES", "WARNING", "CheckResult", "Diagnostic",
    "MissingInputError", "NamedValues", "NamesFileError", "OutputLimits", "RulesError",
    "Slot", "available_variables", "declared_level", "dump_names", "level_variables",
    "load_names", "parse_names", "read_controller_text", "render_all",
    "render_for_terminal", "save_names", "split_lines",
]
