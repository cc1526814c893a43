"""From text (or a file) to a runnable program: parse, check, bind the named values.

This is the one entry point the rest of ExmoR uses. It never raises for anything a user
wrote: whatever the text, the result is a program, or diagnostics saying why there is none
(warnings may come with a program).
"""

from __future__ import annotations

import difflib
import os
from collections.abc import Collection

from exmor.language.compile_cache import cached_compile
from exmor.language.diagnostics import (WARNING, Diagnostic, RulesError, has_errors,
                                        sort_diagnostics)
from exmor.language.header import level_header
from exmor.language.limits import DEFAULT_LIMITS, OutputLimits
from exmor.language.names import DEFAULT_NAMES, NamedValues
from exmor.language.result import CheckResult
from exmor.language.text import read_controller_text
from exmor.language.vocabulary import LEVELS_WITH_GOAL, level_variables
from exmor.rules.checker import check
from exmor.rules.parser import parse
from exmor.rules.program import Program


@cached_compile("<rules>")
def compile_rules(text: str, source: str = "<rules>", *, names: NamedValues = DEFAULT_NAMES,
                  level: str | None = None,
                  available: Collection[str] | None = None,
                  limits: OutputLimits = DEFAULT_LIMITS) -> CheckResult:
    """Parse and check `text` for a level. `level` (avoid, forward, map, goal, explore)
    decides which variables are available unless `available` lists them; with neither,
    every variable is allowed. `limits`: what the wheels drive (outcomes beyond warn)."""
    if available is None and level is not None:
        available = level_variables(level)
    syntax, diagnostics = parse(text, source)
    diagnostics += check(syntax, names, available=available, level=level, limits=limits)
    diagnostics += header_problems(text, source)
    diagnostics = sort_diagnostics(diagnostics)
    program = None
    if not has_errors(diagnostics):
        try:
            program = Program(syntax, names)
        except RulesError as exc:  # cannot happen after a clean check; kept as a guard
            diagnostics += exc.diagnostics
    return CheckResult(program, tuple(diagnostics), syntax, text)


def header_problems(text: str, source: str) -> list[Diagnostic]:
    """A `// level: NAME` header naming a level that does not exist (the window and
    `exmor check` then check the file for no level in particular)."""
    header = level_header(text)
    if header is None or header.level in LEVELS_WITH_GOAL:
        return []
    close = difflib.get_close_matches(header.level, list(LEVELS_WITH_GOAL), n=1)
    hint = f"did you mean `{close[0]}`?" if close else \
        "the levels are " + ", ".join(LEVELS_WITH_GOAL)
    return [Diagnostic(source, header.line, header.col, header.col + len(header.level),
                       WARNING, f"the header names the level `{header.level}`, which does "
                       "not exist, so the file is checked for no level in particular",
                       hint, "unknown-level")]


def load_rules(path: str | os.PathLike[str], *, names: NamedValues = DEFAULT_NAMES,
               level: str | None = None, available: Collection[str] | None = None,
               limits: OutputLimits = DEFAULT_LIMITS) -> CheckResult:
    """`compile_rules` on the file at `path`, named in diagnostics as given."""
    text, problems = read_controller_text(path)
    if text is None:
        return CheckResult(None, tuple(problems))
    return compile_rules(text, str(path), names=names, level=level, available=available,
                         limits=limits)
