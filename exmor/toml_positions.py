"""Where a key is set in TOML text, so a checked value's error can name its line and column.

`tomllib` returns plain dicts without positions. Our readers check values after parsing and
know the key path (`obstacle[2].r`, `start.x`, `names.ir.close`); this module finds the line
that sets it by scanning the text the way TOML is laid out: `[table]` and `[[array]]`
headers, `key = value` lines, and inline tables `{ k = v }` on one line.
"""

from __future__ import annotations

import re

_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]+?)\s*\]\]?")
_KEY = re.compile(r'^\s*("[^"]*"|[A-Za-z0-9_.-]+)\s*=\s*')
_SEGMENT = re.compile(r'("[^"]*"|[^."\[\]]+)(?:\[(\d+)\])?')


def _segments(path: str) -> list[tuple[str, int | None]]:
    return [(m.group(1).strip('"'), int(m.group(2)) if m.group(2) else None)
            for m in _SEGMENT.finditer(path)]


def locate(text: str, path: str, *, at_key: bool = False) -> tuple[int, int] | None:
    """1-based (line, column) of the value of `path`, or of its table when the key is missing.

    `at_key` points at the key instead of its value (for "unknown key" messages). An index
    on the last segments (`points[1]`) names an array element: its line is the key's.
    None when nothing can be found (then the caller names the key alone).
    """
    want = _segments(path)
    if not want:
        return None
    table: list[tuple[str, int | None]] = []
    counters: dict[str, int] = {}
    table_line: dict[tuple, tuple[int, int]] = {(): (1, 1)}
    best: tuple[int, int] | None = None
    for number, line in enumerate(text.splitlines(), start=1):
        header = _HEADER.match(line)
        if header:
            names = [n.strip().strip('"') for n in header.group(2).split(".")]
            if header.group(1) == "[[":
                key = ".".join(names)
                index = counters.get(key, -1) + 1
                counters[key] = index
                table = [(n, None) for n in names[:-1]] + [(names[-1], index)]
                # the array as a whole (an unknown `[[obstacles]]`) is where it begins
                table_line.setdefault(tuple(table[:-1] + [(names[-1], None)]),
                                      (number, header.start(2) + 1))
            else:
                table = [(n, None) for n in names]
            table_line[tuple(table)] = (number, header.start(2) + 1)
            continue
        key = _KEY.match(line)
        if not key:
            continue
        names = [n.strip('"') for n in key.group(1).split(".")]
        here = table + [(n, None) for n in names]
        if len(here) > len(want) or not _prefix(here, want):
            continue
        column = (key.start(1) if at_key else key.end()) + 1
        if len(here) == len(want):
            return number, column
        inner = _inline(line[key.end():], want[len(here):])
        if inner is not None:
            return number, key.end() + inner[1 if at_key else 0] + 1
        best = best or (number, column)  # the key whose inline table lacks the sub-key
    if best is not None:
        return best
    for depth in range(len(want), -1, -1):
        if tuple(want[:depth]) in table_line:
            return table_line[tuple(want[:depth])]
    return None


def _prefix(have: list, want: list) -> bool:
    """Whether the path `have` leads to `want`; indices count only for array tables."""
    return all(h[0] == w[0] and (h[1] is None or h[1] == w[1]) for h, w in zip(have, want))


def _inline(rest: str, want: list[tuple[str, int | None]]) -> tuple[int, int] | None:
    """Offsets in `rest` (an inline table's text) of the nested key's value and of the key."""
    offset = key_at = 0
    for name, _ in want:
        m = re.search(r"[{,]\s*(" + re.escape(name) + r")\s*=\s*", rest[offset:])
        if not m:
            return None
        key_at = offset + m.start(1)
        offset += m.end()
    return offset, key_at


def with_position(source: str, text: str, path: str, *, at_key: bool = False) -> str:
    """`source:LINE:COL` when the key can be located, else just `source`."""
    where = locate(text, path, at_key=at_key)
    return f"{source}:{where[0]}:{where[1]}" if where else source


def value_end(text: str, line: int, column: int) -> int:
    """The column just past the value that starts at (line, column), comments excluded."""
    lines = text.splitlines()
    if not 1 <= line <= len(lines):
        return column + 1
    rest = lines[line - 1][column - 1:].split("#")[0].rstrip()
    return column + max(1, len(rest))
