"""Splits one line of a rule file into tokens, and its `//` comment off the end.

Rules are one per line, so the lexer works line by line: a problem in one line can never
disturb the next. Characters it cannot use become BAD tokens carrying the reason; the
parser reports the first one of a line. Columns are 1-based and count characters (a tab is
one column).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import NamedTuple

from exmor.language.diagnostics import show

NUMBER, IDENT, OP, COLON, SEMI, COMMA, HASH, BAD, END = (
    "number", "word", "operator", "`:`", "`;`", "`,`", "`#`", "bad", "end of line")

_PUNCTUATION = {":": COLON, ";": SEMI, ",": COMMA, "#": HASH}
_DIGITS = frozenset("0123456789")
MAX_NUMBER_CHARS = 40  # longer numbers are refused: nobody means them


class Token(NamedTuple):
    """One token; a tuple because a file has thousands and they must be cheap to make."""

    kind: str
    text: str
    col: int  # 1-based column of the first character
    end_col: int  # column just after the last character
    value: float = 0.0  # for NUMBER
    problem: str = ""  # for BAD: the message
    hint: str | None = None  # for BAD
    code: str = ""  # for BAD: the diagnostic code


@dataclass(frozen=True)
class LexedLine:
    tokens: tuple[Token, ...]
    comment: str | None  # text after `//`, or None
    comment_col: int  # column of the `//`, 0 without a comment


_COMMON = re.compile(r"""
    (?P<space>\s+)
  | (?P<word>[^\W\d]\w*)
  | (?P<number>-?[0-9]+(?:\.[0-9]+)?)(?![\w.])
  | (?P<op>[<>=!≤≥≠]+)
  | (?P<punct>[:;,\#])
""", re.VERBOSE)
"""The well-formed tokens, matched in one step; anything else takes the careful path."""


def _is_word_char(ch: str) -> bool:
    return ch.isalnum() or ch == "_"


def lex_line(line: str) -> LexedLine:
    """Tokens of one line (without its line break)."""
    tokens: list[Token] = []
    i, n = 0, len(line)
    match = _COMMON.match
    while i < n:
        found = match(line, i)
        if found is not None:
            kind, end = found.lastgroup, found.end()
            text = found.group()
            if kind == "word":
                tokens.append(Token(IDENT, text, i + 1, end + 1))
            elif kind == "number" and len(text) <= MAX_NUMBER_CHARS:
                tokens.append(Token(NUMBER, text, i + 1, end + 1, value=float(text)))
            elif kind == "number":
                end = _lex_number(line, i, tokens)
            elif kind == "op":
                tokens.append(Token(OP, text, i + 1, end + 1))
            elif kind == "punct":
                tokens.append(Token(_PUNCTUATION[text], text, i + 1, end + 1))
            i = end
            continue
        ch = line[i]
        if ch == "/":
            if line.startswith("//", i):
                return LexedLine(tuple(tokens), line[i + 2:], i + 1)
            tokens.append(Token(BAD, ch, i + 1, i + 2, problem="a comment starts with `//`",
                                hint="a single `/` means nothing in a rule",
                                code="bad-comment"))
            i += 1
        elif ch in _DIGITS or (ch in "-." and i + 1 < n and line[i + 1] in _DIGITS):
            i = _lex_number(line, i, tokens)  # a number with something glued to it
        else:
            tokens.append(_bad_character(ch, i))
            i += 1
    return LexedLine(tuple(tokens), None, 0)


AND_HINT = "tests are joined with `,`, which means and: `ir0<far, ir1<far`"
OR_HINT = "there is no or: give the other test a rule of its own and jump to it, like `#2`"

_CHARACTER_HINTS = {
    "-": "a negative number is written with the minus sign right before it, like `-5`",
    "+": "write positive numbers without a sign",
    "°": "angles are in degrees already: write the number alone",
    "−": "type the minus sign as a plain `-`", "–": "type the minus sign as a plain `-`",
    "；": "type a plain `;`", "：": "type a plain `:`", "，": "type a plain `,`",
    "＃": "type a plain `#`",
    "&": AND_HINT, "|": OR_HINT,
    "(": "a rule has no brackets: tests are joined with `,`, which means and",
    ")": "a rule has no brackets: tests are joined with `,`, which means and",
}
"""Characters people type by accident (or paste from a document), and what to do instead."""


def _bad_character(ch: str, i: int) -> Token:
    return Token(BAD, ch, i + 1, i + 2, problem=f"unexpected character {show(ch)}",
                 hint=_CHARACTER_HINTS.get(ch), code="bad-character")


def _lex_number(line: str, i: int, tokens: list[Token]) -> int:
    """A number `-?[0-9]+(.[0-9]+)?`; anything glued to it makes the whole a BAD token."""
    n = len(line)
    j = i + 1 if line[i] == "-" else i
    start_digits = j
    while j < n and line[j] in _DIGITS:
        j += 1
    whole_digits = j - start_digits
    if j < n - 1 and line[j] == "." and line[j + 1] in _DIGITS:
        j += 1
        while j < n and line[j] in _DIGITS:
            j += 1
    end = j
    while end < n and (_is_word_char(line[end]) or line[end] == "."):
        end += 1
    text = line[i:end]
    if end > j:
        tokens.append(_bad_number(text, line[i:j], i, end))
        return end
    if whole_digits == 0:  # ".5"
        tokens.append(Token(BAD, text, i + 1, end + 1, problem=f"write `0{text}`, not `{text}`",
                            code="bad-number"))
        return end
    value = float(text) if len(text) <= MAX_NUMBER_CHARS else math.inf
    if not math.isfinite(value):
        tokens.append(Token(BAD, text, i + 1, end + 1, problem="this number is too long",
                            hint=f"a number has at most {MAX_NUMBER_CHARS} characters",
                            code="bad-number"))
        return end
    tokens.append(Token(NUMBER, text, i + 1, end + 1, value=value))
    return end


def _bad_number(text: str, number: str, i: int, end: int) -> Token:
    rest = text[len(number):]
    if rest[:1] in ("e", "E") and rest[1:].isdigit() and rest[1:].isascii():
        return Token(BAD, text, i + 1, end + 1, problem=f"malformed number {show(text)}",
                     hint="write the number out in digits, like `5000`", code="bad-number")
    if rest[:1].isalpha() and "." not in rest and number[-1:] in _DIGITS:
        return Token(BAD, text, i + 1, end + 1,
                     problem=f"write numbers without a unit: `{number}`, not {show(text)}",
                     hint="each variable has a fixed unit: mm, degrees, mm/s or deg/s",
                     code="bad-number")
    if number.startswith(".") or rest.startswith("."):
        return Token(BAD, text, i + 1, end + 1, problem=f"malformed number {show(text)}",
                     hint="a decimal number is written like `12.5`", code="bad-number")
    return Token(BAD, text, i + 1, end + 1, problem=f"malformed number {show(text)}",
                 code="bad-number")
