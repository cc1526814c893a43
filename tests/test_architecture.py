"""Import rules: only exmor.gui loads Qt; the link knows nothing of rules, behaviours or maps."""

import os
import pkgutil
import subprocess
import sys
from pathlib import Path

import exmor

ROOT = Path(__file__).resolve().parents[1]


def test_import_linter_contracts_are_kept(tmp_path):
    from importlinter.cli import lint_imports

    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        code = lint_imports(config_filename=str(ROOT / "pyproject.toml"),
                            cache_dir=str(tmp_path), no_logo=True)
    finally:
        os.chdir(cwd)
    assert code == 0, "an import contract in pyproject.toml is broken (run lint-imports)"


def test_no_module_outside_the_gui_loads_qt_at_run_time():
    names = [m.name for m in pkgutil.walk_packages(exmor.__path__, "exmor.")
             if not m.name.startswith("exmor.gui") and m.name != "exmor.__main__"]
    assert "exmor.khepera.driver" in names
    probe = (
        "import importlib, sys\n"
        f"for n in {names!r}: importlib.import_module(n)\n"
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('PySide6', 'shiboken6'))\n"
        "print(','.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, cwd=ROOT)
    assert out.stdout.strip() == "", f"Qt was loaded by a core module: {out.stdout}"
