"""Every problem of one TOML file, each at the line and column of its key, all at once.

The world, options and calibration readers check a decoded file key by key and tell each
problem here with its key path (`obstacle[2].r`, `motor.speed_limit`): a wrong value, a
missing key, an unknown key. They come out in the order of the file, each as
`FILE:LINE:COL: path: message` (or `FILE: path: message` when the key cannot be found in
the text), so a user fixes a file in one pass instead of one error per try.
"""

from __future__ import annotations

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

    def missing(self, path: str, form: str) -> None:
        self.add(path, f"missing; expected {form}")

    def unknown_keys(self, table: Mapping[str, Any], allowed: Iterable[str], prefix: str,
                     where: str) -> None:
        """Each key of `table` not `allowed`, at the key: `allowed {where}: a, b, c`."""
        allowed = tuple(allowed)
        for key in table:
            if key not in allowed:
                self.add(prefix + toml_key(key),
                         f"unknown key; allowed {where}: {', '.join(allowed)}", at_key=True)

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
