"""Helpers shared by the fuzzy tests: where the golden files are and how they are checked."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from exmor.fuzzy import FuzzyCheckResult, compile_fcl
from exmor.language import declared_level as header_level, read_controller_text

HERE = Path(__file__).parent
ROOT = HERE.parents[1]
VALID = HERE / "valid"
INVALID = HERE / "invalid"
EXAMPLES = ROOT / "examples" / "fuzzy"
WORLDS = ROOT / "examples" / "worlds"

def declared_level(path: Path) -> str | None:
    """The level a test or example file names in a comment: `level: avoid`."""
    return header_level(path.read_bytes().decode("utf-8", errors="replace"))


def check_golden(path: Path) -> FuzzyCheckResult:
    """Check a file as `exmor check --level` would, naming it relative to tests/fuzzy."""
    name = path.relative_to(HERE).as_posix()
    text, problems = read_controller_text(path)
    if text is None:
        return FuzzyCheckResult(None, tuple(dataclasses.replace(d, file=name)
                                            for d in problems))
    return compile_fcl(text, name, level=declared_level(path))


def rendered(result: FuzzyCheckResult) -> str:
    """The plain output for a result: one line per diagnostic, and a final newline."""
    return "".join(d.render() + "\n" for d in result.diagnostics)
