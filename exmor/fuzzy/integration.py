"""What the session and other callers use for `.fcl` files, in their own terms.

`exmor run` (exmor.session) takes `controller_from_file`. This module imports the
controller and so the behaviours; `exmor check` lives in exmor.rules, below the
behaviours, so it takes `exmor.fuzzy.compiler.compile_fcl` and
`exmor.fuzzy.formatter.format_fcl` directly instead of `check_fcl_file`.
"""

from __future__ import annotations

import os

from exmor.fuzzy.compiler import load_fcl
from exmor.fuzzy.controller import FuzzyController
from exmor.rules.diagnostics import Diagnostic
from exmor.rules.names import DEFAULT_NAMES, NamedValues

FCL_SUFFIX = ".fcl"


def is_fcl(path: str | os.PathLike[str]) -> bool:
    """Whether a controller file is a fuzzy controller (by its suffix, in any case)."""
    return os.fspath(path).lower().endswith(FCL_SUFFIX)


def controller_from_file(path: str | os.PathLike[str], *, level: str,
                         names: NamedValues = DEFAULT_NAMES) -> FuzzyController:
    """The fuzzy controller in `path`, checked for `level`; `exmor.rules.RulesError`
    with every diagnostic when the file cannot be read or has errors."""
    return FuzzyController.from_file(path, level=level, names=names)


def check_fcl_file(path: str | os.PathLike[str], *, level: str | None = None,
                   names: NamedValues = DEFAULT_NAMES) -> list[Diagnostic]:
    """Every diagnostic of the file, in reading order (empty: it is fine)."""
    return list(load_fcl(path, names=names, level=level).diagnostics)
