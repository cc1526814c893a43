"""The level a controller file says it is for: `level: avoid` in one of its comments.

The shipped examples (rules and fuzzy controllers alike) name their level in the header
comment, so that the window can put an example to work where it belongs with one click,
and `exmor check` checks a file for the level it names.
"""

from __future__ import annotations

import re
from typing import NamedTuple

_LEVEL = re.compile(r"\blevel:[ \t]*(\w+)")


class LevelHeader(NamedTuple):
    """`level: NAME` as found: the name and where it stands (1-based line and column)."""

    level: str
    line: int
    col: int


def level_header(text: str) -> LevelHeader | None:
    """The first `level: NAME` in `text` with its position, or None."""
    found = _LEVEL.search(text)
    if found is None:
        return None
    before = text[: found.start(1)]
    line = before.count("\n") + 1
    col = found.start(1) - (before.rfind("\n") + 1) + 1
    if line == 1 and text.startswith("\ufeff"):
        col -= 1
    return LevelHeader(found.group(1), line, col)


def declared_level(text: str) -> str | None:
    """The first `level: NAME` in `text`, or None when the file names no level."""
    found = level_header(text)
    return found.level if found else None
