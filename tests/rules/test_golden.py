"""Golden files: valid ones format to their .expected text, invalid ones give exactly the
diagnostics in their .expected file; every kind of diagnostic has an example and a doc."""

from __future__ import annotations

from pathlib import Path

import pytest

from exmor.language import NamesFileError, parse_names
from exmor.rules import CODES, compile_rules, format_program

from .golden import (INVALID, NAMES_INVALID, ROOT, VALID, check_golden, declared_level,
                     rendered)

VALID_FILES = sorted(VALID.glob("*.rules"))
INVALID_FILES = sorted(INVALID.glob("*.rules"))
NAMES_FILES = sorted(NAMES_INVALID.glob("*.toml"))

# Kinds of diagnostic that a rule file alone cannot give; each has its own test elsewhere.
NOT_FROM_A_RULE_FILE = {
    "unreadable": "test_check_command.py::test_a_missing_file_is_an_error",
    "not-available": "test_checker.py::test_a_level_may_offer_fewer_variables",
    "name-gone": "test_slot.py::test_names_that_drop_a_used_name_are_refused",
    "names-file": "names_invalid/",
    "name-contradiction": "test_warnings.py::test_contradicting_names_warn_at_their_first_use",
}


def _expected(path: Path) -> str:
    return path.with_suffix(".expected").read_text(encoding="utf-8")


def test_there_are_golden_files():
    assert len(VALID_FILES) >= 5 and len(INVALID_FILES) >= 30 and NAMES_FILES


@pytest.mark.parametrize("path", VALID_FILES, ids=lambda p: p.name)
def test_valid_file_checks_clean_and_formats_to_expected(path):
    result = check_golden(path)
    assert result.diagnostics == ()
    formatted = format_program(result.program)
    assert formatted == _expected(path)
    again = compile_rules(formatted, path.name, level=declared_level(path))
    assert again.program == result.program
    assert format_program(again.program) == formatted


@pytest.mark.parametrize("path", INVALID_FILES, ids=lambda p: p.name)
def test_invalid_file_gives_exactly_the_expected_diagnostics(path):
    result = check_golden(path)
    assert rendered(result) == _expected(path)
    assert result.diagnostics, "an invalid example must give at least one diagnostic"
    assert (result.program is None) == any(d.is_error for d in result.diagnostics)


@pytest.mark.parametrize("path", NAMES_FILES, ids=lambda p: p.name)
def test_invalid_names_file_gives_exactly_the_expected_diagnostics(path):
    with pytest.raises(NamesFileError) as caught:
        parse_names(path.read_text(encoding="utf-8"), f"names_invalid/{path.name}")
    assert "".join(d.render() + "\n" for d in caught.value.diagnostics) == _expected(path)


def test_every_kind_of_diagnostic_has_a_golden_example():
    found = {d.code for path in INVALID_FILES for d in check_golden(path).diagnostics}
    assert found <= set(CODES), f"codes missing from CODES: {found - set(CODES)}"
    missing = set(CODES) - found - set(NOT_FROM_A_RULE_FILE)
    assert not missing, f"no golden file in tests/rules/invalid/ shows {sorted(missing)}"


def test_every_kind_of_diagnostic_is_in_the_reference():
    reference = (ROOT / "docs" / "rules.md").read_text(encoding="utf-8")
    missing = [code for code in CODES if f"`{code}`" not in reference]
    assert not missing, f"docs/rules.md does not explain {missing}"
