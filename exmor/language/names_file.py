"""Reading and writing named values in an options file (TOML).

The options file has one table per category under `names`; a file lists only what it
changes, and every name it does not mention keeps its default:

    [names.ir]        # sensor distances, mm
    close = 45
    very_close = 20   # a new name

Other tables in the file (options of other parts of ExmoR) are ignored here. Every problem
is reported at once, with FILE:LINE:COL of the offending key and its dotted name.
"""

from __future__ import annotations

import os
import re

from exmor.atomic import write_text_atomically
from exmor.language.diagnostics import ERROR, WARNING, Diagnostic, RulesError
from exmor.language.name_order import name_contradictions
from exmor.language.names import DEFAULT_NAMES, NamedValues, name_problem
from exmor.language.text import not_utf8_diagnostic
from exmor.language.vocabulary import CATEGORIES, VARIABLES
from exmor.toml_positions import locate, value_end
from exmor.text_file import NotUtf8Error, read_text
from exmor.toml_reader import TomlError, read_toml

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+\Z")


class NamesFileError(RulesError):
    """An options file whose named values cannot be used; carries all its diagnostics."""


def load_names(path: str | os.PathLike[str], base: NamedValues = DEFAULT_NAMES) -> NamedValues:
    """The named values of `base` changed by the options file at `path`."""
    source = str(path)
    try:
        text = read_text(path)
    except OSError as exc:
        raise NamesFileError([Diagnostic(source, 0, 0, 0, ERROR,
                                         f"cannot read the file ({exc.strerror or exc})",
                                         code="unreadable")]) from None
    except NotUtf8Error as exc:
        raise NamesFileError([not_utf8_diagnostic(source, exc)]) from None
    return parse_names(text, source, base)


def parse_names(text: str, source: str = "<names>",
                base: NamedValues = DEFAULT_NAMES) -> NamedValues:
    """Like `load_names`, from the text of an options file."""
    try:
        document = read_toml(text)
    except TomlError as exc:
        raise NamesFileError([_syntax_diagnostic(source, exc)]) from None
    problems: list[Diagnostic] = []

    def problem(key: tuple[str, ...], message: str, hint: str | None = None) -> None:
        dotted = _dotted(key)
        line, col = locate(text, dotted) or (1, 1)
        end = value_end(text, line, col)
        problems.append(Diagnostic(source, line, col, end, ERROR, f"{dotted}: {message}",
                                   hint, "names-file"))

    names = document.get("names", {})
    if not isinstance(names, dict):
        problem(("names",), "must be a table of categories, like [names.ir]")
        raise NamesFileError(problems)
    tables = base.as_dict()
    for category, table in names.items():
        if category not in CATEGORIES:
            problem(("names", category), "there is no such category",
                    f"the categories are {', '.join(CATEGORIES)}")
            continue
        if not isinstance(table, dict):
            problem(("names", category), "must be a table of names and numbers")
            continue
        for name, value in table.items():
            reason = name_problem(category, name, value)
            if reason:
                unit = CATEGORIES[category].unit
                hint = f"in {unit}" if unit and "number" in reason else None
                if name in VARIABLES:
                    hint = None
                problem(("names", category, name), reason, hint)
            else:
                tables[category][name] = float(value)
    if problems:
        raise NamesFileError(problems)
    return NamedValues(tables)


def names_warnings(text: str, source: str, names: NamedValues) -> list[Diagnostic]:
    """Named values that contradict their words (`near` farther than `close`), each at
    the key of the options file `text` that set one of them (the file still loads)."""
    found = []
    for contradiction in name_contradictions(names):
        line = col = end = 0
        for name in contradiction.names:
            where = locate(text, _dotted(("names", contradiction.category, name)))
            if where is not None:
                line, col = where
                end = value_end(text, line, col)
                break
        found.append(Diagnostic(source, line, col, end, WARNING,
                                f"names.{contradiction.category}: {contradiction.message}",
                                contradiction.promise, "name-contradiction"))
    return found


def load_names_with_warnings(path: str | os.PathLike[str], base: NamedValues = DEFAULT_NAMES
                             ) -> tuple[NamedValues, list[Diagnostic]]:
    """`load_names`, and the warnings of `names_warnings` for the file."""
    names = load_names(path, base)
    text = read_text(path)
    return names, names_warnings(text, str(path), names)


def dump_names(names: NamedValues) -> str:
    """The text of an options file holding every named value (what `load_names` reads)."""
    out = ["# ExmoR named values: the words rule files use instead of numbers.",
           "# A word is looked up in the category of the variable it is compared with",
           "# or assigned to. Names left out of a file keep their defaults.", ""]
    for key, category in CATEGORIES.items():
        unit = f", {category.unit}" if category.unit else ""
        out.append(f"[names.{key}]  # {category.plural}{unit}")
        for name, value in names.table(key).items():
            out.append(f"{name} = {_toml_number(value)}")
        out.append("")
    return "\n".join(out)


def save_names(path: str | os.PathLike[str], names: NamedValues) -> None:
    """Write `names` to `path` atomically (a temporary file, then a rename)."""
    write_text_atomically(path, dump_names(names))


def _dotted(key: tuple[str, ...]) -> str:
    """A TOML key path as written in a file: `names.ir.close`, quoted where needed."""
    return ".".join(part if _BARE_KEY.match(part) else f'"{part}"' for part in key)


def _toml_number(value: float) -> str:
    return str(int(value)) if value.is_integer() and abs(value) < 1e15 else repr(value)


def _syntax_diagnostic(source: str, error: TomlError) -> Diagnostic:
    return Diagnostic(source, error.line, error.column, error.column + 1, ERROR,
                      f"{error.reason} (TOML syntax)", code="names-file")
