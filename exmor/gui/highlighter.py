"""Syntax colours for controller files, from each language's own lexer.

Colouring with the lexer the checker uses (instead of regular expressions of our own)
means a word is coloured as a variable exactly when the checker reads it as one; the
language (exmor.language_registry) says which parts to colour, the styles here how.
"""

from __future__ import annotations

from PySide6.QtGui import QColor, QFont, QSyntaxHighlighter, QTextCharFormat, QTextDocument

from exmor.language import DEFAULT_NAMES, NamedValues
from exmor.language_registry import RULES, Language


def _format(colour: str, *, bold: bool = False, italic: bool = False) -> QTextCharFormat:
    fmt = QTextCharFormat()
    fmt.setForeground(QColor(colour))
    if bold:
        fmt.setFontWeight(QFont.Weight.Bold)
    fmt.setFontItalic(italic)
    return fmt


STYLES: dict[str, QTextCharFormat] = {
    "rule": _format("#1f3f8f", bold=True),  # the rule number before `:`
    "keyword": _format("#00609e", bold=True),  # FCL's FUZZIFY, TERM, IF, …
    "number": _format("#0a7a6a"),
    "variable": _format("#7a2d99", bold=True),
    "name": _format("#a65d00"),  # a named value: close, fast, r_slow
    "operator": _format("#b0003a", bold=True),
    "jump": _format("#1f6fd1", bold=True),  # `#N`
    "comment": _format("#7a7a7a", italic=True),
    "bad": _format("#d00000", bold=True),
}


def utf16_offset(text: str, index: int) -> int:
    """Qt counts UTF-16 units, the rules count characters: the Qt offset of `index`."""
    head = text[:index]
    return len(head) + sum(1 for ch in head if ord(ch) > 0xFFFF)


class ControllerHighlighter(QSyntaxHighlighter):
    """Colours the text in the editor's language, line by line; the language's
    `highlight` says what to colour, this only paints it."""

    def __init__(self, document: QTextDocument, names: NamedValues = DEFAULT_NAMES,
                 language: Language = RULES) -> None:
        super().__init__(document)
        self._names = set(names.all_names())
        self._language = language
        self._states: dict[str, int] = {}  # a line's state handed on, as Qt's block state

    def set_names(self, names: NamedValues) -> None:
        self._names = set(names.all_names())
        self.rehighlight()

    def set_language(self, language: Language) -> None:
        if language is not self._language:
            self._language = language
            self.rehighlight()

    def highlightBlock(self, text: str) -> None:  # noqa: N802 - Qt's name
        before = self._state_of(self.previousBlockState())
        painted, after = self._language.highlight(text, self._names, before)
        for start, end, style in painted:
            self._paint(text, start, end, STYLES[style])
        self.setCurrentBlockState(-1 if after is None else
                                  self._states.setdefault(after, len(self._states)))

    def _state_of(self, number: int) -> str | None:
        return next((state for state, n in self._states.items() if n == number), None)

    def _paint(self, text: str, start: int, end: int, fmt: QTextCharFormat) -> None:
        first = utf16_offset(text, start)
        self.setFormat(first, utf16_offset(text, end) - first, fmt)
