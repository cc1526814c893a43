"""The level a controller file says it is for: `level: avoid` in one of its comments.

The shipped examples (rules and fuzzy controllers alike) name their level in the header
comment, so that the window can put an example to work where it belongs with one click.
"""

from __future__ import annotations

import re

_LEVEL = re.compile(r"\blevel:\s*(\w+)")


def declared_level(text: str) -> str | None:
    """The first `level: NAME` in `text`, or None when the file names no level."""
    found = _LEVEL.search(text)
    return found.group(1) if found else None
