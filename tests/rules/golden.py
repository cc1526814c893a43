"""Helpers shared by the rule tests: where the golden files are and how they are checked."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

from exmor.language import LEVELS_WITH_GOAL, CheckResult, read_controller_text
from exmor.rules import compile_rules

HERE = Path(__file__).parent
ROOT = HERE.parents[1]
VALID = HERE / "valid"
INVALID = HERE / "invalid"
NAMES_INVALID = HERE / "names_invalid"
EXAMPLES = ROOT / "examples" / "rules"

_LEVEL = re.compile(r"^//\s*level:\s*(\w+)\s*$", re.MULTILINE)


def declared_level(path: Path) -> str | None:
    """The level a test or example file declares in a `// level: NAME` comment line."""
    found = _LEVEL.search(path.read_bytes().decode("utf-8", errors="replace"))
    return found.group(1) if found else None


def check_golden(path: Path) -> CheckResult:
    """Check a file as `exmor check` would (for the level its header names, if that is a
    level), naming it relative to tests/rules."""
    name = path.relative_to(HERE).as_posix()
    text, problems = read_controller_text(path)
    if text is None:
        return CheckResult(None, tuple(dataclasses.replace(d, file=name) for d in problems))
    level = declared_level(path)
    return compile_rules(text, name, level=level if level in LEVELS_WITH_GOAL else None)


def rendered(result: CheckResult) -> str:
    """The plain output for a result: one line per diagnostic, and a final newline."""
    return "".join(d.render() + "\n" for d in result.diagnostics)
