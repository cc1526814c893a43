"""Every TOML file ExmoR reads goes through here, so each reader says the same thing, in
the same form, about text it cannot decode: a syntax error, or nesting too deep.

`tomllib` descends recursively into arrays and inline tables, so a value nested a few
hundred deep (`a = [[[[...]]]]`) ends in a RecursionError, and a key dotted thousands of
times (`a.a.a...`) decodes into a structure that breaks every recursive walk after it. No
ExmoR file nests more than four deep; `MAX_NESTING` allows far more and refuses the rest
with the line and column where the limit is passed. The check costs nothing on a good
file beyond one walk of the decoded values; the text is scanned only when a file is bad.
"""

from __future__ import annotations

import re
import tomllib
from typing import Any

MAX_NESTING = 32
"""Deepest nesting of tables and arrays a file may have (the top-level table is 0)."""

_SYNTAX_POSITION = re.compile(r"\s*\(at line (\d+), column (\d+)\)$")
_SYNTAX_AT_END = re.compile(r"\s*\(at end of document\)$")
_TOKEN = re.compile(r'''(?P<comment>\#[^\n]*)
    |(?P<string>"""(?:\\.|[^\\])*?"""|\'\'\'.*?\'\'\'|"(?:\\.|[^"\\\n])*"|'[^'\n]*')
    |(?P<open>\[\[|[\[{])|(?P<close>\]\]|[\]}])|(?P<dot>\.)|(?P<equals>=)|(?P<comma>,)|(?P<newline>\n)
    ''', re.VERBOSE | re.DOTALL)

WINDOWS_PATHS = ("write a Windows path in single quotes ('C:\\kurs\\cal.toml'), where a "
                 "backslash is a backslash, or with forward slashes (\"C:/kurs/cal.toml\")")
"""How to write a Windows path in TOML, for messages about one that went wrong: in double
quotes a backslash starts an escape (\\U is a hex escape, \\n a line feed)."""


class TomlError(ValueError):
    """TOML text that cannot be decoded: where (1-based line and column) and why."""

    def __init__(self, line: int, column: int, reason: str) -> None:
        super().__init__(f"{line}:{column}: {reason}")
        self.line = line
        self.column = column
        self.reason = reason

    def message(self, source: str) -> str:
        """`source:LINE:COL: reason (TOML syntax)`, as every reader reports it."""
        return f"{source}:{self.line}:{self.column}: {self.reason} (TOML syntax)"


def read_toml(text: str) -> dict[str, Any]:
    """The decoded document; TomlError for bad syntax or nesting beyond MAX_NESTING."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        line, column, reason = syntax_error_position(text, str(exc))
        hint = _decimal_comma(text, line, column) or _windows_path(text, line, column)
        raise TomlError(line, column, reason + hint) from None
    except RecursionError:
        raise _too_deep(text) from None
    if _depth_exceeds(data, MAX_NESTING):
        raise _too_deep(text)
    return data


def _decimal_comma(text: str, line: int, column: int) -> str:
    """The hint for a number written with a decimal comma (`close = 4,5`), where the
    syntax error points at the comma between two digits; "" elsewhere."""
    lines = text.split("\n")
    row = lines[line - 1] if 1 <= line <= len(lines) else ""
    at = column - 1
    if not (0 < at < len(row) - 1 and row[at] == ","):
        return ""
    whole = re.search(r"-?\d+$", row[:at])
    part = re.match(r"\d+", row[at + 1:])
    if whole is None or part is None:
        return ""
    return f"; numbers take a decimal point: {whole.group()}.{part.group()}, not " \
           f"{whole.group()},{part.group()}"


def _windows_path(text: str, line: int, column: int) -> str:
    """The hint for a Windows path in double quotes ("C:\\Users\\anna" is a bad \\U
    escape), where the syntax error points just after a backslash in a double-quoted
    string; "" elsewhere."""
    lines = text.split("\n")
    row = lines[line - 1] if 1 <= line <= len(lines) else ""
    before = row[:column]
    if "\\" not in before[-3:] or before.count('"') % 2 == 0:
        return ""
    return f"; {WINDOWS_PATHS}"


def syntax_error_position(text: str, message: str) -> tuple[int, int, str]:
    """(line, column, reason) from a `tomllib.TOMLDecodeError` message.

    tomllib appends "(at line L, column C)", or "(at end of document)" for errors at the
    very end, where the position is then the end of the text.
    """
    found = _SYNTAX_POSITION.search(message)
    if found:
        return int(found.group(1)), int(found.group(2)), message[: found.start()]
    line = text.count("\n") + 1
    column = len(text) - text.rfind("\n")
    return line, column, _SYNTAX_AT_END.sub("", message)


def _depth_exceeds(data: Any, limit: int) -> bool:
    """Whether tables and arrays nest deeper than `limit` below `data` (no recursion)."""
    stack = [(data, 0)]
    while stack:
        value, depth = stack.pop()
        children = value.values() if isinstance(value, dict) else value
        for child in children:
            if isinstance(child, (dict, list)):
                if depth + 1 > limit:
                    return True
                stack.append((child, depth + 1))
    return False


def _too_deep(text: str) -> TomlError:
    line, column = nesting_position(text, MAX_NESTING) or (1, 1)
    return TomlError(line, column, f"tables and arrays nested more than {MAX_NESTING} deep; "
                     f"expected at most {MAX_NESTING} levels")


def nesting_position(text: str, limit: int) -> tuple[int, int] | None:
    """(line, column) of the bracket, brace or dot of a key that first nests deeper than
    `limit`, counting as tomllib builds the document: each `[`/`{` of a value, each part
    of a dotted key or table header but the last, and an array of tables' element."""
    stack: list[tuple[str, int]] = []  # open "[" or "{" and the depth outside it
    depth = header = 0
    in_key = at_line_start = True
    for token in _TOKEN.finditer(text):
        kind = token.lastgroup
        if kind in ("comment", "string"):
            at_line_start = False
            continue
        char = token.group()
        if kind == "newline":
            if not stack:
                depth, in_key, at_line_start = header, True, True
            continue
        if kind == "open" and char[0] == "[" and not stack and at_line_start:
            # A table header: each part is a table; `[[` makes the last an array of
            # tables, whose element is one level more.
            in_key = True
            depth = 2 if char == "[[" else 1
            stack.append(("H", 0))
        elif kind == "open":
            for offset, bracket in enumerate(char):
                stack.append((bracket, depth))
                depth += 1
                if depth > limit:
                    return _line_column(text, token.start() + offset)
            in_key = char == "{"
        elif kind == "close":
            for _ in char:
                if stack:
                    opener, outside = stack.pop()
                    if opener == "H":
                        header = depth
                    else:
                        depth = outside
            in_key = False
        elif kind == "dot" and in_key:
            depth += 1
            if depth > limit:
                return _line_column(text, token.start())
        elif kind == "equals":
            in_key = False
        elif kind == "comma" and stack and stack[-1][0] == "{":
            depth, in_key = stack[-1][1] + 1, True
        elif kind == "comma" and stack and stack[-1][0] == "[":
            depth = stack[-1][1] + 1
        at_line_start = False
    return None


def _line_column(text: str, offset: int) -> tuple[int, int]:
    return text.count("\n", 0, offset) + 1, offset - text.rfind("\n", 0, offset)
