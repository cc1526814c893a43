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


def _packages_graph() -> dict[str, set[str]]:
    """Which exmor package imports which: every module counted in its package (a
    module directly in exmor counts as its own node), imports inside one package left out."""
    import grimp

    graph = grimp.build_graph("exmor")

    def package(module: str) -> str:
        if module in graph.modules and graph.find_children(module):
            return module
        return module.rpartition(".")[0] if module.count(".") > 1 else module

    edges: dict[str, set[str]] = {}
    for module in graph.modules:
        for imported in graph.find_modules_directly_imported_by(module):
            source, target = package(module), package(imported)
            if source != target and not target.startswith(source + ".") \
                    and not source.startswith(target + "."):
                edges.setdefault(source, set()).add(target)
    return edges


def _a_cycle(edges: dict[str, set[str]]) -> list[str] | None:
    """One cycle of the graph (its nodes in order), or None when there is none."""
    done: set[str] = set()

    def visit(node: str, path: list[str]) -> list[str] | None:
        if node in path:
            return path[path.index(node):] + [node]
        if node in done:
            return None
        for target in sorted(edges.get(node, ())):
            found = visit(target, path + [node])
            if found:
                return found
        done.add(node)
        return None

    for start in sorted(edges):
        found = visit(start, [])
        if found:
            return found
    return None


def test_no_exmor_package_imports_one_that_imports_it_back():
    edges = _packages_graph()
    assert "exmor.language" in edges["exmor.rules"] and "exmor.language" in edges["exmor.fuzzy"]
    assert _a_cycle(edges) is None, " -> ".join(_a_cycle(edges))


def test_the_cycle_finder_sees_a_cycle():
    assert _a_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _a_cycle({"a": {"b"}, "b": {"c"}}) is None


def test_every_part_of_exmor_is_in_the_layers_contract():
    import tomllib

    config = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))
    contracts = config["tool"]["importlinter"]["contracts"]
    layers = next(c for c in contracts if c["type"] == "layers")["layers"]
    named = {name.strip(" ()") for layer in layers for name in layer.split("|")}
    parts = {f"exmor.{m.name}" for m in pkgutil.iter_modules(exmor.__path__)} - {"exmor.__main__"}
    assert parts - named == set()
