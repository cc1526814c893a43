"""What the editor colours in a line of FCL, from the lexer the reader uses: keywords,
numbers, rule variables, named values, comments and bad characters.

A `(* … *)` or `/* … */` comment may span lines: the state handed from one line to the
next is the closer still awaited (None outside a comment).
"""

from __future__ import annotations

from collections.abc import Collection

from exmor.fuzzy.cursor import KEYWORDS
from exmor.fuzzy.lexer import BAD, CLOSERS, NUMBER, WORD, Token, lex
from exmor.language.vocabulary import VARIABLES

Painted = tuple[int, int, str]
"""A part of a line to colour: [start, end) character indices and a style name."""


def highlight_line(line: str, names: Collection[str],
                   state: str | None = None) -> tuple[list[Painted], str | None]:
    """The parts of one line to colour, and the comment closer the next line awaits."""
    painted: list[Painted] = []
    start = 0
    if state is not None:
        end = line.find(state)
        if end < 0:
            return [(0, len(line), "comment")], state
        start = end + len(state)
        painted.append((0, start, "comment"))
    lexed = lex(line[start:])
    for token in lexed.tokens:
        style = _style(token, names)
        if style is not None:
            painted.append((start + token.col - 1, start + token.end_col - 1, style))
    for comment in lexed.comments:
        first = start + comment.col - 1
        painted.append((first, first + len(comment.text), "comment"))
    opener = lexed.unclosed_comment
    return painted, None if opener is None else CLOSERS[opener.text]


def _style(token: Token, names: Collection[str]) -> str | None:
    if token.kind == NUMBER:
        return "number"
    if token.kind == WORD:
        if token.keyword in KEYWORDS:
            return "keyword"
        if token.text in VARIABLES:
            return "variable"
        return "name" if token.text in names else None
    if token.kind == BAD:
        return "bad"
    return None
