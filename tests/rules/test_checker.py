"""Checking: where problems are reported, which variables a level offers, recovery."""

from __future__ import annotations

import pytest

from exmor.language import ERROR, WARNING, available_variables, level_variables
from exmor.rules import compile_rules


def diagnostics(text: str, **kwargs):
    return compile_rules(text, "t.rules", **kwargs).diagnostics


def test_columns_are_one_based_and_the_span_covers_the_word():
    (d,) = diagnostics("0: ir0<far; v=fsat")
    assert (d.line, d.col, d.end_col) == (1, 15, 19)  # `fsat`
    assert d.render() == "t.rules:1:15: error: unknown named value `fsat` (did you mean `fast`?)"


def test_a_tab_counts_as_one_column():
    (d,) = diagnostics("0:\tir9<far; v=0")
    assert (d.col, d.end_col) == (4, 7)


def test_line_numbers_count_blank_and_comment_lines():
    (d,) = diagnostics("// one\n\n// three\n0: ir0<far; v=0\n5: ir9<far; v=0\n".replace(
        "0: ir0<far; v=0", "0: ir0<far; v=0; #5"))
    assert d.line == 5


def test_every_problem_of_a_file_is_reported_at_once():
    text = "0: ir0=>far; #1\n1 ir0<far; v=0\n2: ir1<far v=0\n3: ir9<far; v=0\n4: ir0<far; v=fsat"
    found = diagnostics(text)
    assert [d.line for d in found] == [1, 2, 3, 4, 5]
    assert all(d.severity == ERROR for d in found)


def test_a_line_with_a_syntax_error_does_not_cause_false_jump_or_reach_errors():
    found = diagnostics("0: ir0<far; #1; #2\n1: ir0 far; v=0\n2: ir1<far; v=0")
    assert [d.code for d in found] == ["missing-operator"]


def test_without_a_level_every_variable_is_allowed():
    assert diagnostics("0: rho<near, ir0<far, amb3<dark, raw1>weak, beta>zero; v=0") == ()


@pytest.mark.parametrize("level", ["avoid", "forward", "map"])
def test_levels_without_a_goal_refuse_goal_variables(level):
    (d,) = diagnostics("0: alpha>pos_small; v=0, phi=r_fast", level=level)
    assert d.code == "goal-variable"
    assert f"level `{level}` has no goal" in d.message


@pytest.mark.parametrize("level", ["goal", "explore"])
def test_levels_with_a_goal_offer_rho_alpha_beta(level):
    assert diagnostics("0: rho<near, alpha>zero, beta<zero; v=0", level=level) == ()


def test_the_checker_takes_the_available_variables_directly():
    (d,) = diagnostics("0: rho<near; v=0", available=available_variables(has_goal=False))
    assert d.code == "goal-variable" and "this level has no goal" in d.message


def test_a_level_may_offer_fewer_variables():
    (d,) = diagnostics("0: amb0<dark; v=0", available={"ir0", "v", "phi"}, level="map")
    assert d.code == "not-available"
    assert d.render() == "t.rules:1:4: error: level `map` does not offer `amb0`"


def test_unknown_levels_are_a_programming_error():
    with pytest.raises(ValueError, match="unknown level 'fly'"):
        level_variables("fly")


def test_unreachable_rules_are_a_warning_and_the_program_still_runs():
    result = compile_rules("0: ir0<far; v=0; v=fast\n3: ir0<far; v=0", "t.rules")
    (d,) = result.diagnostics
    assert d.severity == WARNING and d.code == "unreachable"
    assert result.program is not None


def test_a_rule_reached_only_through_another_is_reachable():
    assert diagnostics("0: ir0<far; #5; #7\n5: ir1<far; #9; v=0\n7: ir2<far; v=1\n"
                       "9: ir3<far; v=2") == ()


def test_a_jump_back_is_an_error_whatever_the_order_in_the_file():
    found = diagnostics("5: ir0<far; v=0\n0: ir0<far; #5\n7: ir0<far; #5; v=0")
    assert [d.code for d in found if d.is_error] == ["jump-back"]


def test_an_unknown_word_with_an_unknown_variable_is_reported_once_each():
    found = diagnostics("0: speeed<fsat; v=0")
    assert [d.code for d in found] == ["unknown-variable", "unknown-name"]


def test_a_word_known_in_another_category_is_a_mismatch_not_unknown():
    (d,) = diagnostics("0: ir0<pos_big; v=0")
    assert d.code == "category-mismatch"
    assert d.message == "`pos_big` is an angle, but `ir0` is a sensor distance"


def test_custom_names_are_checked_in_their_category():
    from exmor.language import DEFAULT_NAMES

    names = DEFAULT_NAMES.with_value("v", "crawl", 10)
    assert diagnostics("0: ir0<far; v=crawl", names=names) == ()
    (d,) = diagnostics("0: ir0<crawl; v=0", names=names)
    assert d.message == "`crawl` is a speed, but `ir0` is a sensor distance"
