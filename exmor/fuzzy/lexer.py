"""Splits an FCL file into tokens and comments, with the line and column of each.

FCL is free-form (a rule may span lines), so the lexer works on the whole text. A
character it cannot use becomes a BAD token carrying the reason; the parser reports it as
the error of the statement it stands in, so one stray character gives one message.
Columns are 1-based and count characters (a tab is one column).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import NamedTuple

from exmor.language.diagnostics import show
from exmor.language.text import keyboard_form, split_lines

WORD, NUMBER, ASSIGN, COLON, SEMI, COMMA, LPAREN, RPAREN, DOTDOT, BAD, EOF = (
    "word", "number", "`:=`", "`:`", "`;`", "`,`", "`(`", "`)`", "`..`", "bad",
    "end of file")

MAX_NUMBER_CHARS = 40  # longer numbers are refused: nobody means them
LARGEST_NUMBER = 1e9
"""Numbers lie between -1E9 and 1E9, and none but 0 is nearer 0 than 1E-9: millimetres,
degrees and sensor values need nothing beyond, and `1E309` (infinite), `1E300` (whose
range overflowed while a shape was drawn) or `1E-5000` (read as 0) never ran, nor did the
formatter's digits-only form of them read back."""

_PUNCTUATION = {":=": ASSIGN, "..": DOTDOT, ":": COLON, ";": SEMI, ",": COMMA,
                "(": LPAREN, ")": RPAREN}

COMMENT_STYLES = "comments are `(* … *)`, `/* … */` or `//`"

# Block comments: IEC 61131-7's `(* … *)`, and the C style `/* … */` that FCL files written
# for jFuzzyLogic use. Neither nests.
CLOSERS = {"(*": "*)", "/*": "*/"}

_HINTS = {
    "\u2212": "use the ASCII minus `-`",
    "\u2013": "use the ASCII minus `-`",
    "\u2026": "a RANGE is written `(a .. b)` with two dots",
    "\uff1a": "use the ASCII colon `:`",
    "\uff1b": "use the ASCII semicolon `;`",
    "\uff0c": "use the ASCII comma `,`",
    "\u00b0": "angles are in degrees already: write the number alone",
    "=": "FCL assigns with `:=`",
    "{": COMMENT_STYLES,
    "#": COMMENT_STYLES,
    "/": COMMENT_STYLES,
}

_TOKEN = re.compile(r"""
    (?P<space>[ \t\r\f\v]+)
  | (?P<newline>\n)
  | (?P<line_comment>//[^\n]*)
  | (?P<block_comment>\(\*|/\*)
  | (?P<word>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<number>[+-]?[0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)
  | (?P<punct>:=|\.\.|[:;,()])
""", re.VERBOSE)


class Token(NamedTuple):
    """One token; `value` is the number of a NUMBER, `problem` the message of a BAD."""

    kind: str
    text: str
    line: int
    col: int  # 1-based column of the first character
    end_col: int  # column just after the last character
    value: float = 0.0
    problem: str = ""
    hint: str | None = None
    code: str = ""

    @property
    def span(self) -> tuple[int, int, int]:
        return (self.line, self.col, self.end_col)

    @property
    def keyword(self) -> str:
        """The word in capitals (FCL keywords are case-insensitive); "" for other kinds."""
        return self.text.upper() if self.kind == WORD else ""


@dataclass(frozen=True)
class Comment:
    """A comment as written, delimiters included; a `(* … *)` or `/* … */` one may span
    lines."""

    text: str
    line: int
    col: int
    end_line: int
    after_code: bool = False  # a token stands before it on its line (a trailing comment)


@dataclass(frozen=True)
class Lexed:
    tokens: tuple[Token, ...]  # always ends with an EOF token
    comments: tuple[Comment, ...]
    lines: tuple[str, ...]
    unclosed_comment: Token | None  # the `(*` or `/*` of a comment that never ends


def lex(text: str) -> Lexed:
    """Every token and comment of `text` (a byte-order mark is skipped)."""
    if text.startswith("\ufeff"):
        text = text[1:]
    tokens: list[Token] = []
    comments: list[Comment] = []
    unclosed: Token | None = None
    line, line_start, pos = 1, 0, 0
    while pos < len(text):
        found = _TOKEN.match(text, pos)
        col = pos - line_start + 1
        kind = found.lastgroup if found else None
        if kind == "space":
            pos = found.end()
        elif kind == "newline":
            pos, line, line_start = pos + 1, line + 1, pos + 1
        elif kind == "line_comment":
            comments.append(Comment(found.group().rstrip("\r"), line, col, line,
                                    _code_before(tokens, line)))
            pos = found.end()
        elif kind == "block_comment":
            opener = found.group()
            end = text.find(CLOSERS[opener], pos + 2)
            if end < 0:
                unclosed = Token(BAD, opener, line, col, col + 2)
                comments.append(Comment(text[pos:].rstrip("\n\r"), line, col, line,
                                        _code_before(tokens, line)))
                break
            body = text[pos:end + 2]
            comments.append(Comment(body, line, col, line + body.count("\n"),
                                    _code_before(tokens, line)))
            newlines = body.count("\n")
            if newlines:
                line += newlines
                line_start = pos + body.rfind("\n") + 1
            pos = end + 2
        elif kind == "word":
            tokens.append(Token(WORD, found.group(), line, col, col + len(found.group())))
            pos = found.end()
        elif kind == "number":
            token, pos = _number(text, found, line, col)
            tokens.append(token)
        elif kind == "punct":
            punct = found.group()
            tokens.append(Token(_PUNCTUATION[punct], punct, line, col, col + len(punct)))
            pos = found.end()
        else:
            token, pos = _bad(text, pos, line, col)
            tokens.append(token)
    last_col = pos - line_start + 1
    tokens.append(Token(EOF, "", line, last_col, last_col + 1))
    return Lexed(tuple(tokens), tuple(comments), tuple(split_lines(text)), unclosed)


def _code_before(tokens: list[Token], line: int) -> bool:
    return bool(tokens) and tokens[-1].line == line


def _number(text: str, found: re.Match[str], line: int, col: int) -> tuple[Token, int]:
    """A NUMBER, or a BAD token for `50mm`, `1.2.3`, `12.` and overlong numbers."""
    end = rest = found.end()
    follows = text[end:end + 2]
    if follows[:1].isalnum() or follows[:1] == "_":
        while rest < len(text) and (text[rest].isalnum() or text[rest] == "_"):
            rest += 1
        written = text[found.start():rest]
        return Token(BAD, written, line, col, col + len(written),
                     problem=f"write numbers without a unit: {show(found.group())}, "
                             f"not {show(written)}",
                     hint="each variable has a fixed unit", code="bad-number"), rest
    if follows[:1] == "." and follows != "..":
        rest += 1
        while rest < len(text) and (text[rest].isalnum() or text[rest] == "."):
            rest += 1
        written = text[found.start():rest]
        return Token(BAD, written, line, col, col + len(written),
                     problem=f"{show(written)} is not a number",
                     hint="write numbers as `12`, `-2.5` or `1.5E3`", code="bad-number"), rest
    written = found.group()
    if len(written) > MAX_NUMBER_CHARS:
        return Token(BAD, written, line, col, col + len(written),
                     problem=f"a number of more than {MAX_NUMBER_CHARS} characters",
                     code="bad-number"), end
    value = float(written)
    too_large = not abs(value) <= LARGEST_NUMBER  # (infinite too)
    too_small = abs(value) < 1 / LARGEST_NUMBER and bool(
        written.lower().partition("e")[0].strip("+-0."))  # a nought read as 0 is none
    if too_large or too_small:
        return Token(BAD, written, line, col, col + len(written),
                     problem=f"the number {show(written)} is too "
                             f"{'large' if too_large else 'small'}",
                     hint="numbers lie between -1E9 and 1E9, and none but 0 is nearer 0 "
                          "than 1E-9", code="bad-number"), end
    return Token(NUMBER, written, line, col, col + len(written), value=value), end


def _bad(text: str, pos: int, line: int, col: int) -> tuple[Token, int]:
    """A BAD token for the character at `pos` (`.5` is a malformed number)."""
    ch = text[pos]
    if ch == "." and pos + 1 < len(text) and text[pos + 1].isdigit():
        end = pos + 1
        while end < len(text) and (text[end].isalnum() or text[end] == "."):
            end += 1
        written = text[pos:end]
        return Token(BAD, written, line, col, col + len(written),
                     problem=f"{show(written)} is not a number",
                     hint=f"write `0{written}`" if written[1:].isdigit() else None,
                     code="bad-number"), end
    plain = keyboard_form(ch)
    hint = _HINTS.get(ch) or (f"write the plain {show(plain)}" if plain != ch and plain.isascii()
                              else None)  # `٢` or `ｉ`, as a keyboard layout typed them
    return Token(BAD, ch, line, col, col + 1, problem=f"unexpected character {show(ch)}",
                 hint=hint, code="bad-character"), pos + 1
