"""Problems found in a controller file (rules or fuzzy) or an options file, and how they
are shown.

Both languages report with these, so `exmor check` and the editor show every file alike.
A diagnostic carries its file, a 1-based line and column span and a message in the
student's words. It renders as one greppable line, ``FILE:LINE:COL: error: message (hint)``;
on a terminal the source line follows with a caret under the span, as compilers do.
"""

from __future__ import annotations

import unicodedata
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

ERROR = "error"
WARNING = "warning"


@dataclass(frozen=True)
class Diagnostic:
    """One problem: where it is (1-based; end_col exclusive) and what to do about it."""

    file: str
    line: int
    col: int
    end_col: int
    severity: str  # ERROR or WARNING
    message: str
    hint: str | None = None
    code: str = ""

    @property
    def is_error(self) -> bool:
        return self.severity == ERROR

    def render(self) -> str:
        """The one-line form: ``FILE:LINE:COL: severity: message (hint)``."""
        where = f"{self.file}:{self.line}:{self.col}" if self.line > 0 else self.file
        text = f"{where}: {self.severity}: {self.message}"
        return f"{text} ({self.hint})" if self.hint else text

    def __str__(self) -> str:
        return self.render()


class RulesError(Exception):
    """Raised by the few calls that cannot return diagnostics; carries them all."""

    def __init__(self, diagnostics: Sequence[Diagnostic]) -> None:
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        super().__init__("\n".join(d.render() for d in self.diagnostics))


def sort_diagnostics(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    """In reading order: file, line, column (stable for equal positions)."""
    return sorted(diagnostics, key=lambda d: (d.file, d.line, d.col))


def has_errors(diagnostics: Iterable[Diagnostic]) -> bool:
    return any(d.is_error for d in diagnostics)


def show(text: str, limit: int = 40) -> str:
    """User text quoted for a message, with invisible characters spelled out as U+XXXX,
    and so is a combining mark with nothing before it to sit on (an accent typed alone
    showed as a bare backtick pair)."""
    shown = "".join(ch if _visible(ch) and not (k == 0 and unicodedata.category(ch)[0] == "M")
                    else f"U+{ord(ch):04X}" for k, ch in enumerate(text))
    if len(shown) > limit:
        shown = shown[: limit - 1] + "…"
    return f"`{shown}`"


def _visible(ch: str) -> bool:
    return ch.isprintable() and unicodedata.category(ch) not in ("Zs", "Cf") or ch == " "


# -- terminal rendering ------------------------------------------------------------------

_COLOURS = {ERROR: "\x1b[1;31m", WARNING: "\x1b[1;33m"}
_BOLD, _CARET, _RESET = "\x1b[1m", "\x1b[1;32m", "\x1b[0m"
_WINDOW = 100  # characters of a long source line shown around the span


def render_for_terminal(diagnostic: Diagnostic, lines: Sequence[str] | None,
                        colour: bool = True) -> str:
    """The one-line form, then the source line with ^~~~ under the span."""
    d = diagnostic
    where = f"{d.file}:{d.line}:{d.col}" if d.line > 0 else d.file
    if colour:
        head = (f"{_BOLD}{where}:{_RESET} {_COLOURS.get(d.severity, '')}{d.severity}:{_RESET} "
                f"{_BOLD}{d.message}{_RESET}")
    else:
        head = f"{where}: {d.severity}: {d.message}"
    if d.hint:
        head += f" ({d.hint})"
    if not lines or not 1 <= d.line <= len(lines):
        return head
    source = lines[d.line - 1]
    start, end = d.col - 1, max(d.end_col - 1, d.col)
    first = max(0, min(start, len(source)) - _WINDOW // 2)
    shown = source[first: first + _WINDOW]
    prefix = "…" if first > 0 else ""
    suffix = "…" if first + _WINDOW < len(source) else ""
    safe = "".join(ch if ch == "\t" or _visible(ch) else "\N{REPLACEMENT CHARACTER}"
                   for ch in shown)
    pad = "".join("\t" if ch == "\t" else " " for ch in shown[: start - first])
    width = max(1, min(end, first + _WINDOW + 1) - start)
    marker = "^" + "~" * (width - 1)
    if colour:
        marker = f"{_CARET}{marker}{_RESET}"
    gutter = f"{d.line:>5} | "
    blank = " " * (len(gutter) - 2) + "| "
    return f"{head}\n{gutter}{prefix}{safe}{suffix}\n{blank}{' ' * len(prefix)}{pad}{marker}"


def render_all(diagnostics: Iterable[Diagnostic], *, terminal: bool = False,
               colour: bool = True,
               sources: Mapping[str, Sequence[str]] | None = None) -> str:
    """Several diagnostics, one per line (plain) or with their source lines (terminal)."""
    if not terminal:
        return "\n".join(d.render() for d in diagnostics)
    sources = sources or {}
    return "\n".join(render_for_terminal(d, sources.get(d.file), colour) for d in diagnostics)
