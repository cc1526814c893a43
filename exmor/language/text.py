"""Controller files as text: reading one, numbering its lines, writing its numbers.

Both languages read their files here, so a file that cannot be read or is not UTF-8 gets
the same diagnostic whatever its language, and a line number means the same line in
the editor, in `exmor check` and in a run log.
"""

from __future__ import annotations

import os
import unicodedata
from decimal import Decimal

from exmor.language.diagnostics import ERROR, Diagnostic
from exmor.text_file import NotUtf8Error, read_text, unread_reason


def read_controller_text(path: str | os.PathLike[str]) -> tuple[str | None, list[Diagnostic]]:
    """The text of a controller file, or diagnostics: unreadable, or not UTF-8 (with its
    place)."""
    source = str(path)
    if not source.strip():  # Path("") would read the folder ".", and say so
        return None, [Diagnostic(source, 0, 0, 0, ERROR, "an empty file name: give the file's "
                                 "name", code="unreadable")]
    try:
        return read_text(path), []
    except OSError as exc:
        return None, [Diagnostic(source, 0, 0, 0, ERROR,
                                 f"cannot read the file ({unread_reason(path, exc)})",
                                 code="unreadable")]
    except NotUtf8Error as exc:
        return None, [not_utf8_diagnostic(source, exc)]


def not_utf8_diagnostic(source: str, exc: NotUtf8Error) -> Diagnostic:
    """The diagnostic of a file that is not UTF-8, at its first bad byte."""
    return Diagnostic(source, exc.line, exc.column, exc.column + 1, ERROR, exc.reason,
                      exc.hint, "not-utf8")


def split_lines(text: str) -> list[str]:
    """Lines as an editor numbers them: split at LF, a CR before the LF dropped."""
    if text.startswith("\ufeff"):
        text = text[1:]
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return [line[:-1] if line.endswith("\r") else line for line in lines]


def format_number(value: float) -> str:
    """`5`, `-2.5`, `0.001`: digits only, no exponent, no trailing zeros (what the rule
    language can read, and the fuzzy one)."""
    if value == 0:
        return "0"
    if value.is_integer():
        return str(int(value))
    return format(Decimal(repr(value)), "f")


def decimal_comma_hint(whole: str, part: str) -> str:
    """What both languages say of a number written with a decimal comma (`5,5`), as German
    and French keyboards give it: the digits before the comma and after it."""
    return f"numbers take a decimal point: `{whole}.{part}`, not `{whole},{part}`"


def keyboard_form(word: str) -> str:
    """`word` with every digit of another script (`٣`, `３`) as its ASCII digit and
    compatibility letters (full-width `ｉｒ`) as plain ones: what the student meant when a
    keyboard layout or an input method typed the name (`ir٣` was "did you mean `ir7`?")."""
    plain = unicodedata.normalize("NFKC", word)
    return "".join(str(unicodedata.digit(ch)) if not ch.isascii() and unicodedata.digit(ch, None)
                   is not None else ch for ch in plain)
