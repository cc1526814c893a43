"""Every problem of one TOML file, each at the line and column of its key, all at once.

The world, options and calibration readers check a decoded file key by key and tell each
problem here with its key path (`obstacle[2].r`, `motor.speed_limit`): a wrong value, a
missing key, an unknown key. They come out in the order of the file, each as
`FILE:LINE:COL: path: message` (or `FILE: path: message` when the key cannot be found in
the text), so a user fixes a file in one pass instead of one error per try.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping
from typing import Any

from exmor.problems import FileProblems
from exmor.toml_positions import locate
from exmor.toml_reader import TomlError, read_toml
from exmor.toml_text import show, toml_key


class TomlProblems:
    """The problems found so far in the text of one file named `source`."""

    def __init__(self, source: str, text: str) -> None:
        self.source = source
        self.text = text
        self._found: list[tuple[tuple[int, int], str]] = []

    def __bool__(self) -> bool:
        return bool(self._found)

    @property
    def messages(self) -> list[str]:
        """Every message, in the order of the file (those without a position first)."""
        return [message for _, message in sorted(self._found, key=lambda f: f[0])]

    def add(self, path: str, message: str, *, at_key: bool = False) -> None:
        """A problem of the key `path`, placed at its value (`at_key`: at the key)."""
        where = locate(self.text, path, at_key=at_key)
        place = f"{self.source}:{where[0]}:{where[1]}" if where else self.source
        self.add_at(where or (0, 0), f"{place}: {path}: {message}")

    def add_at(self, where: tuple[int, int], message: str) -> None:
        """A message already placed (FILE:LINE:COL: ...); `where` orders it, (0, 0) first."""
        self._found.append((where, message))

    def expected(self, path: str, form: str, value: Any) -> None:
        self.add(path, f"expected {form}, got {show(value)}")

    def not_one_of(self, path: str, choices: Iterable[str], value: Any,
                   meanings: Mapping[str, str] | None = None) -> None:
        """`value` is none of the words `choices`: which it most likely meant, by its
        spelling or by `meanings` (other words for a choice: a rectangle is a box)."""
        choices = tuple(choices)
        form = "one of " + ", ".join(show(c) for c in choices)
        meant = None
        if isinstance(value, str):
            word = value.strip().lower()
            meant = (meanings or {}).get(word) or next(
                iter(difflib.get_close_matches(word, choices, n=1, cutoff=0.6)), None)
        self.add(path, f"expected {form}, got {show(value)}"
                 + (f" (did you mean {show(meant)}?)" if meant else ""))

    def missing(self, path: str, form: str) -> None:
        self.add(path, f"missing; expected {form}")

    def unknown_keys(self, table: Mapping[str, Any], allowed: Iterable[str], prefix: str,
                     where: str, meanings: Mapping[str, str] | None = None) -> None:
        """Each key of `table` not `allowed`, at the key: `allowed {where}: a, b, c`, with
        the key it most likely meant, by its spelling or by `meanings` (other words for a
        key: a box's width is its w)."""
        allowed = tuple(allowed)
        for key in table:
            if key not in allowed:
                close = [m for m in [(meanings or {}).get(key.lower())] if m in allowed] \
                    or difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
                meant = f" (did you mean {close[0]}?)" if close else ""
                self.add(prefix + toml_key(key),
                         f"unknown key{meant}; allowed {where}: {', '.join(allowed)}",
                         at_key=True)

    def raise_if_any(self, error: type[FileProblems]) -> None:
        """Raise `error` with every message when there is any."""
        if self._found:
            raise error(self.messages)


def decode(text: str, source: str, error: type[FileProblems]) -> dict[str, Any]:
    """The decoded document; `error` naming the place of a syntax error or deep nesting."""
    try:
        return read_toml(text)
    except TomlError as exc:
        raise error([exc.message(source)]) from None
