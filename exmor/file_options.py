"""Command-line options whose values are file names (`--world`, `--log`, `--out`).

An empty value ("--log ''", a variable that was not set in a script) is the path ".", and
so it used to be: "--world ''" said "cannot read: Is a directory" of a folder the user
never named, and "--log ''" or "--log /" raised a traceback while working out the log's
sidecar name. These argparse types refuse such values at once; argparse names the option.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def file_name(word: str) -> Path:
    """argparse `type=` for a file (or folder) to read or fill: anything but an empty
    name."""
    if not word.strip():
        raise argparse.ArgumentTypeError("an empty file name: give the file's name")
    return Path(word)


def output_file(word: str) -> Path:
    """argparse `type=` for a file to write: its name must name a file, not a folder
    ("." or "/", whose name a sidecar's cannot be made from)."""
    path = file_name(word)
    if path.name in ("", ".", ".."):
        raise argparse.ArgumentTypeError(f"{word!r} is a folder: give a file name")
    return path
