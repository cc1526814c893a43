"""The controller files a command is given: file arguments as given, folders searched,
patterns matched.

A teacher collects a class's work into one folder, a subfolder per student; `exmor
compare hand-ins/` (and `exmor check hand-ins/`) takes every controller file under it, so
that nobody is forgotten on the command line. Hidden files and folders (editor back-ups,
`.git`) are skipped. A pattern (`hand-ins/*.rules`, `hand-ins/**/goal.rules`) is matched
here when no file has that very name: the shells of Windows (cmd, PowerShell) hand it
over unexpanded, and a teacher there would otherwise be told that no such file exists.
"""

from __future__ import annotations

import glob
import os
from collections.abc import Sequence
from pathlib import Path

from exmor.language_registry import known_language


class InputError(ValueError):
    """An argument that names no file to compare; the message says which and why."""

    def __init__(self, argument: Path, reason: str) -> None:
        super().__init__(f"{argument}: {reason}")
        self.argument, self.reason = argument, reason


PATTERN_CHARACTERS = "*?["


def controller_files(folder: Path) -> list[Path]:
    """Every .rules and .fcl file under `folder`, at any depth, sorted by their path
    below it; names starting with a dot (files or folders) are skipped. A link to a file
    since deleted is listed too, and its check says why it cannot be read: skipped, a
    missing hand-in went unnoticed. (Pipes and devices are no hand-ins.)"""
    found = []
    for path in folder.rglob("*"):
        below = path.relative_to(folder).parts
        if any(part.startswith(".") for part in below):
            continue
        if known_language(path) is not None and (path.is_file() or _dangling(path)):
            found.append(below)
    return [folder.joinpath(*below) for below in sorted(found)]


def _dangling(path: Path) -> bool:
    return path.is_symlink() and not path.exists()


def expand_argument(argument: Path, plugin_names: Sequence[str] = ()) -> list[Path]:
    """The controller files one argument stands for: a folder's (`controller_files`), a
    pattern's matches (folders among them searched, files of other kinds left out), or
    the file itself. `plugin_names` are registered controllers, names rather than files.
    InputError for a path that does not exist, a pattern that matches no controller file
    and a folder without one."""
    if argument.is_dir():
        found = controller_files(argument)
        if not found:
            raise InputError(argument, "no .rules or .fcl file in this folder")
        return found
    if argument.exists() or str(argument) in plugin_names:
        return [argument]
    if any(character in str(argument) for character in PATTERN_CHARACTERS):
        found = []
        for match in sorted(glob.glob(str(argument), recursive=True)):
            path = Path(match)
            if path.is_dir():
                found += controller_files(path)
            elif known_language(path) is not None and (path.is_file() or _dangling(path)):
                found.append(path)
        if not found:
            raise InputError(argument, "no .rules or .fcl file matches this pattern")
        return found
    raise InputError(argument, "no such file or folder")


def expand_arguments(arguments: Sequence[Path],
                     plugin_names: Sequence[str] = ()) -> list[Path]:
    """The files to compare, in the order given, each argument replaced by its files
    (`expand_argument`); a file given twice (also through a folder) counts once.
    InputError for the first argument that stands for no file."""
    files: list[Path] = []
    seen: set[Path] = set()
    for argument in arguments:
        for path in expand_argument(argument, plugin_names):
            key = Path(os.path.abspath(path))
            if key not in seen:
                seen.add(key)
                files.append(path)
    return files
