"""Syntax colours for rule files, from the rule language's own lexer.

Colouring with the lexer the checker uses (instead of regular expressions of our own)
means a word is coloured as a variable exactly when the checker reads it as one.
"""

from __future__ import annotations

from PySide6.QtGui import QColor, QFont, QSyntaxHighlighter, QTextCharFormat, QTextDocument

from exmor.rules import DEFAULT_NAMES, VARIABLES, NamedValues
from exmor.rules.lexer import BAD, COLON, HASH, IDENT, NUMBER, OP, Token, lex_line


def _format(colour: str, *, bold: bool = False, italic: bool = False) -> QTextCharFormat:
    fmt = QTextCharFormat()
    fmt.setForeground(QColor(colour))
    if bold:
        fmt.setFontWeight(QFont.Weight.Bold)
    fmt.setFontItalic(italic)
    return fmt


STYLES: dict[str, QTextCharFormat] = {
    "rule": _format("#1f3f8f", bold=True),  # the rule number before `:`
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


class RulesHighlighter(QSyntaxHighlighter):
    """Numbers, variables, named values, operators, jumps and comments, line by line."""

    def __init__(self, document: QTextDocument, names: NamedValues = DEFAULT_NAMES) -> None:
        super().__init__(document)
        self._names = set(names.all_names())

    def set_names(self, names: NamedValues) -> None:
        self._names = set(names.all_names())
        self.rehighlight()

    def highlightBlock(self, text: str) -> None:  # noqa: N802 - Qt's name
        lexed = lex_line(text)
        tokens = lexed.tokens
        for i, token in enumerate(tokens):
            style = self._style(token, tokens[i - 1] if i else None,
                                tokens[i + 1] if i + 1 < len(tokens) else None)
            if style is not None:
                self._paint(text, token.col - 1, token.end_col - 1, STYLES[style])
        if lexed.comment is not None:
            self._paint(text, lexed.comment_col - 1, len(text), STYLES["comment"])

    def _style(self, token: Token, before: Token | None, after: Token | None) -> str | None:
        if token.kind == NUMBER:
            if before is None and after is not None and after.kind == COLON:
                return "rule"
            if before is not None and before.kind == HASH:
                return "jump"
            return "number"
        if token.kind == HASH:
            return "jump"
        if token.kind == IDENT:
            if token.text in VARIABLES:
                return "variable"
            return "name" if token.text in self._names else None
        if token.kind == OP:
            return "operator"
        if token.kind == BAD:
            return "bad"
        return None

    def _paint(self, text: str, start: int, end: int, fmt: QTextCharFormat) -> None:
        first = utf16_offset(text, start)
        self.setFormat(first, utf16_offset(text, end) - first, fmt)
