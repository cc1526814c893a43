"""Golden files: valid ones check clean and format to their .expected text, invalid ones
give exactly the diagnostics in their .expected file; every kind of diagnostic has an
example here (or a test of its own) and a line in docs/fuzzy.md."""

from __future__ import annotations

from pathlib import Path

import pytest

from exmor.fuzzy import FCL_CODES, compile_fcl, format_fcl

from .golden import INVALID, ROOT, VALID, check_golden, declared_level, rendered

VALID_FILES = sorted(VALID.glob("*.fcl"))
INVALID_FILES = sorted(INVALID.glob("*.fcl"))

# Kinds of diagnostic that a file alone cannot give; each has its own test elsewhere.
NOT_FROM_A_FILE = {
    "unreadable": "test_controller.py::test_a_missing_file_raises_rules_error",
    "not-available": "test_controller.py::test_a_level_that_gives_fewer_variables_refuses",
    "name-gone": "test_controller.py::test_named_values_that_drop_a_used_name_are_refused",
}


def _expected(path: Path) -> str:
    return path.with_suffix(".expected").read_text(encoding="utf-8")


def test_there_are_golden_files():
    assert len(VALID_FILES) >= 10 and len(INVALID_FILES) >= 30


@pytest.mark.parametrize("path", VALID_FILES, ids=lambda p: p.name)
def test_valid_file_checks_clean_and_formats_to_expected(path):
    result = check_golden(path)
    assert result.diagnostics == ()
    formatted = format_fcl(result.program)
    assert formatted == _expected(path)
    again = compile_fcl(formatted, path.name, level=declared_level(path))
    assert again.diagnostics == ()
    assert again.program == result.program
    assert format_fcl(again.program) == formatted


@pytest.mark.parametrize("path", INVALID_FILES, ids=lambda p: p.name)
def test_invalid_file_gives_exactly_the_expected_diagnostics(path):
    result = check_golden(path)
    assert rendered(result) == _expected(path)
    assert result.diagnostics, "an invalid example must give at least one diagnostic"
    assert (result.program is None) == any(d.is_error for d in result.diagnostics)


def test_every_kind_of_diagnostic_has_a_golden_example():
    found = {d.code for path in INVALID_FILES for d in check_golden(path).diagnostics}
    assert found <= set(FCL_CODES), f"codes missing from FCL_CODES: {found - set(FCL_CODES)}"
    missing = set(FCL_CODES) - found - set(NOT_FROM_A_FILE)
    assert not missing, f"no golden file in tests/fuzzy/invalid/ shows {sorted(missing)}"


def test_every_kind_of_diagnostic_is_in_the_reference():
    reference = (ROOT / "docs" / "fuzzy.md").read_text(encoding="utf-8")
    missing = [code for code in FCL_CODES if f"`{code}`" not in reference]
    assert not missing, f"docs/fuzzy.md does not explain {missing}"


def test_anything_outside_the_subset_is_called_not_supported():
    messages = [d.message for path in INVALID_FILES for d in check_golden(path).diagnostics
                if d.code == "not-supported"]
    assert len(messages) >= 20
    assert all(m.endswith(" is not supported") or m.endswith(" are not supported")
               for m in messages)
