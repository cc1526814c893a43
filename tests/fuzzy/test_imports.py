"""exmor.fuzzy stays a core package, a peer of exmor.rules: stdlib, numpy and
exmor.language; scikit-fuzzy only in the reference; never the rules, the behaviours, Qt."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import exmor.behaviours
import exmor.fuzzy
from tests.behaviours.test_imports import imported_modules

FUZZY = Path(exmor.fuzzy.__file__).parent
BEHAVIOURS = Path(exmor.behaviours.__file__).parent
ALLOWED_EXMOR = ("exmor.language", "exmor.fuzzy")


def test_the_fuzzy_package_imports_only_what_it_may():
    bad = {}
    for path in sorted(FUZZY.glob("*.py")):
        for module in imported_modules(path):
            top = module.split(".")[0]
            if top == "exmor":
                ok = any(module == a or module.startswith(a + ".") for a in ALLOWED_EXMOR)
            elif top == "skfuzzy":
                ok = path.name == "reference.py"
            else:
                ok = top in sys.stdlib_module_names or top == "numpy"
            if not ok:
                bad.setdefault(path.name, []).append(module)
    assert bad == {}


def test_only_the_controllers_module_of_the_behaviours_imports_the_fuzzy_package():
    """The behaviours run both languages alike: one module wraps each in a Controller."""
    users = {path.name for path in sorted(BEHAVIOURS.rglob("*.py"))
             if any(m.startswith("exmor.fuzzy") for m in imported_modules(path))}
    assert users == {"controllers.py"}


def test_the_fuzzy_language_loads_no_rules_no_behaviours_no_scikit_fuzzy_no_qt():
    probe = ("import sys, exmor.fuzzy, exmor.fuzzy.compiler, exmor.fuzzy.formatter\n"
             "print(sorted(m for m in sys.modules if m.split('.')[0] in "
             "('skfuzzy', 'PySide6', 'shiboken6') or m.startswith('exmor.behaviours')"
             " or m.startswith('exmor.rules')))\n")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, cwd=Path(__file__).resolve().parents[2])
    assert out.stdout.strip() == "[]"


def test_every_module_keeps_to_one_job_in_under_about_400_lines():
    long = {p.name: n for p in FUZZY.glob("*.py")
            if (n := len(p.read_text("utf-8").splitlines())) > 420}
    assert long == {}
