"""What compiling a controller text gives, in every language: a program or the reasons
why there is none."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from exmor.language.diagnostics import Diagnostic


@dataclass(frozen=True)
class CheckResult:
    """A program (None when there are errors) and every diagnostic, in reading order;
    `syntax` is the language's tree of the text, `text` the text itself."""

    program: Any
    diagnostics: tuple[Diagnostic, ...]
    syntax: Any = None
    text: str = ""

    @property
    def ok(self) -> bool:
        return self.program is not None

    @property
    def errors(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.is_error)

    @property
    def warnings(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if not d.is_error)
