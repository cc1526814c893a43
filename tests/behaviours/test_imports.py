"""exmor.behaviours stays a pure core: stdlib, numpy and the leaves below it, nothing else."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import exmor.behaviours

PACKAGE = Path(exmor.behaviours.__file__).parent
ALLOWED_EXMOR = ("exmor.units", "exmor.body", "exmor.geometry", "exmor.quick_init",
                 "exmor.language", "exmor.rules", "exmor.fuzzy", "exmor.behaviours")


def imported_modules(path: Path) -> set[str]:
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text("utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            if node.module == "exmor":
                found.update(f"exmor.{alias.name}" for alias in node.names)
            else:
                found.add(node.module)
    return found


def test_behaviours_import_only_stdlib_numpy_and_the_allowed_exmor_modules():
    bad = {}
    for path in sorted(PACKAGE.glob("*.py")):
        for module in imported_modules(path):
            top = module.split(".")[0]
            if top == "exmor":
                ok = any(module == a or module.startswith(a + ".") for a in ALLOWED_EXMOR)
            else:
                ok = top in sys.stdlib_module_names or top == "numpy"
            if not ok:
                bad.setdefault(path.name, []).append(module)
    assert bad == {}


def test_the_checker_sees_a_forbidden_import(tmp_path):
    sample = tmp_path / "sample.py"
    sample.write_text("from exmor import units\nfrom exmor.khepera import driver\n", "utf-8")
    assert imported_modules(sample) == {"exmor.units", "exmor.khepera"}
