"""Where the window finds the shipped examples and files it must not overwrite."""

from __future__ import annotations

from pathlib import Path

import exmor

PACKAGE_DIR = Path(exmor.__file__).resolve().parent


def examples_dir() -> Path:
    """`examples/` of a source checkout (worlds and rules); the current folder if absent."""
    candidate = PACKAGE_DIR.parent / "examples"
    return candidate if candidate.is_dir() else Path.cwd()


def example_files(kind: str, pattern: str) -> list[Path]:
    """The shipped examples of one kind (`worlds`, `rules`), sorted by name."""
    folder = examples_dir() / kind
    return sorted(folder.glob(pattern)) if folder.is_dir() else []


def is_shipped(path: Path) -> bool:
    """Whether a file is part of the installed package (its default rules): saving over
    it would change every user's defaults, so the editor saves such a file under a new
    name."""
    try:
        Path(path).resolve().relative_to(PACKAGE_DIR)
    except ValueError:
        return False
    return True
