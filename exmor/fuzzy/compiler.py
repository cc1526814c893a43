"""From FCL text (or a file) to a runnable fuzzy controller: read, check, bind.

The one entry point the rest of ExmoR uses, shaped like `exmor.rules.compile_rules`: it
never raises for anything a user wrote. Syntax errors are all reported at once; the
meaning is checked when the syntax is clean, and the numbers when the meaning is.
"""

from __future__ import annotations

import os
from collections.abc import Collection
from dataclasses import dataclass

from exmor.fuzzy.binder import bind
from exmor.fuzzy.checker import check
from exmor.fuzzy.parser import parse
from exmor.fuzzy.program import FuzzyProgram
from exmor.fuzzy.syntax import FclFile
from exmor.language.compile_cache import cached_compile
from exmor.language.diagnostics import has_errors, sort_diagnostics
from exmor.language.names import DEFAULT_NAMES, NamedValues
from exmor.language.result import CheckResult
from exmor.language.text import read_controller_text
from exmor.language.vocabulary import level_variables


@dataclass(frozen=True)
class FuzzyCheckResult(CheckResult):
    """A controller (None when there are errors) and every diagnostic, in reading order:
    the shared `CheckResult`, holding a `FuzzyProgram` and an `FclFile`."""

    program: FuzzyProgram | None
    syntax: FclFile | None = None


@cached_compile("<fcl>")
def compile_fcl(text: str, source: str = "<fcl>", *, names: NamedValues = DEFAULT_NAMES,
                level: str | None = None,
                available: Collection[str] | None = None) -> FuzzyCheckResult:
    """Read and check `text` for a level (avoid, forward, map, goal, explore), which
    decides the rule variables its inputs may read unless `available` lists them; with
    neither, every variable is allowed."""
    if available is None and level is not None:
        available = level_variables(level)
    tree, diagnostics, comments = parse(text, source)
    program = None
    if not has_errors(diagnostics):
        layout, problems = check(tree, available=available, level=level)
        diagnostics += problems
        if layout is not None:
            model, problems = bind(layout, names, source)
            diagnostics += problems
            if model is not None:
                program = FuzzyProgram(tree, layout, names, comments, model=model)
    return FuzzyCheckResult(program, tuple(sort_diagnostics(diagnostics)), tree, text)


def load_fcl(path: str | os.PathLike[str], *, names: NamedValues = DEFAULT_NAMES,
             level: str | None = None,
             available: Collection[str] | None = None) -> FuzzyCheckResult:
    """`compile_fcl` on the file at `path`, named in diagnostics as given; a file that
    cannot be read, or is not UTF-8, gives a diagnostic too."""
    text, problems = read_controller_text(path)
    if text is None:
        return FuzzyCheckResult(None, tuple(problems))
    return compile_fcl(text, str(path), names=names, level=level, available=available)
