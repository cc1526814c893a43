"""How values look in TOML, for the files ExmoR writes and the messages its readers give.

A message quotes a bad value as the user would write it (`got "fast"`, `got [1, 2]`), so
every reader shows values the same way, and every writer writes numbers the same way
(40 rather than 40.0).
"""

from __future__ import annotations

import json
import math
from typing import Any

SHOWN_LENGTH = 60
"""Longest value a message quotes; a longer one is cut and ends in "..."."""


def toml_number(value: float) -> str:
    """A number as TOML writes it: 40 rather than 40.0, else the shortest exact form."""
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value)
    if math.isfinite(value) and float(value).is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))


def toml_string(text: str) -> str:
    """A TOML basic string."""
    # JSON's escapes are a subset of TOML basic-string escapes; TOML also bars a raw DEL.
    return json.dumps(text, ensure_ascii=False).replace("\x7f", "\\u007f")


def toml_key(key: str) -> str:
    """A key as a segment of a dotted path (quoted unless bare)."""
    bare = key and key.isascii() and all(c.isalnum() or c in "_-" for c in key)
    return key if bare else toml_string(key)  # `"wïdth"`, as the file has it, not "w\u00efdth"


def show(value: Any, limit: int | None = SHOWN_LENGTH) -> str:
    """A value as written in TOML (`limit`: shortened for messages, None: whole)."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, int):
        text = str(value)
    elif isinstance(value, float):
        text = repr(value) if math.isfinite(value) else str(value)
    elif isinstance(value, str):
        text = toml_string(value)
    elif isinstance(value, (list, tuple)):
        text = "[" + ", ".join(show(v) for v in value) + "]"
    elif isinstance(value, dict):
        text = "{ " + ", ".join(f"{toml_key(k)} = {show(v)}" for k, v in value.items()) + " }"
    else:
        text = str(value)  # dates and times
    return text if limit is None or len(text) <= limit else text[: limit - 3] + "..."
