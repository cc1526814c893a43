"""What the editor colours in a line of rules, from the lexer the checker uses: a word is
coloured as a variable exactly when the checker reads it as one."""

from __future__ import annotations

from collections.abc import Collection

from exmor.language.vocabulary import VARIABLES
from exmor.rules.lexer import BAD, COLON, HASH, IDENT, NUMBER, OP, Token, lex_line

Painted = tuple[int, int, str]
"""A part of a line to colour: [start, end) character indices and a style name."""


def highlight_line(line: str, names: Collection[str],
                   state: str | None = None) -> tuple[list[Painted], str | None]:
    """The parts of one line to colour (rule numbers, numbers, variables, named values,
    operators, jumps, comments, bad characters). Rules hold no state across lines."""
    lexed = lex_line(line)
    tokens = lexed.tokens
    painted: list[Painted] = []
    for i, token in enumerate(tokens):
        style = _style(token, tokens[i - 1] if i else None,
                       tokens[i + 1] if i + 1 < len(tokens) else None, names)
        if style is not None:
            painted.append((token.col - 1, token.end_col - 1, style))
    if lexed.comment is not None:
        painted.append((lexed.comment_col - 1, len(line), "comment"))
    return painted, None


def _style(token: Token, before: Token | None, after: Token | None,
           names: Collection[str]) -> str | None:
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
        return "name" if token.text in names else None
    if token.kind == OP:
        return "operator"
    if token.kind == BAD:
        return "bad"
    return None
