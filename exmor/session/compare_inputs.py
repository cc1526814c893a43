"""The files `exmor compare` compares: file arguments as given, folders searched.

A teacher collects a class's work into one folder, a subfolder per student; `exmor
compare hand-ins/` takes every controller file under it, so that nobody is forgotten on
the command line. Hidden files and folders (editor back-ups, `.git`) are skipped.
"""

from __future__ import annotations

from collections.abc import Sequence
import os
from pathlib import Path

from exmor.language_registry import known_language


class InputError(ValueError):
    """An argument that names no file to compare; the message says which and why."""


def controller_files(folder: Path) -> list[Path]:
    """Every .rules and .fcl file under `folder`, at any depth, sorted by their path
    below it; names starting with a dot (files or folders) are skipped."""
    found = []
    for path in folder.rglob("*"):
        below = path.relative_to(folder).parts
        if any(part.startswith(".") for part in below):
            continue
        if known_language(path) is not None and path.is_file():
            found.append(below)
    return [folder.joinpath(*below) for below in sorted(found)]


def expand_arguments(arguments: Sequence[Path],
                     plugin_names: Sequence[str] = ()) -> list[Path]:
    """The files to compare, in the order given, each folder replaced by its controller
    files; a file given twice (also through a folder) counts once. `plugin_names` are
    registered controllers, which are names, not files. InputError for a path that does
    not exist and for a folder without a controller file."""
    files: list[Path] = []
    seen: set[Path] = set()
    for argument in arguments:
        if argument.is_dir():
            found = controller_files(argument)
            if not found:
                raise InputError(f"{argument}: no .rules or .fcl file in this folder")
        elif argument.exists() or str(argument) in plugin_names:
            found = [argument]
        else:
            raise InputError(f"{argument}: no such file or folder")
        for path in found:
            key = Path(os.path.abspath(path))
            if key not in seen:
                seen.add(key)
                files.append(path)
    return files
