"""Evaluation, rule by rule: what a student's rules make the robot do on one tick."""

from __future__ import annotations

import math

import pytest

from exmor.language import DEFAULT_NAMES, MissingInputError
from exmor.rules import Decision, compile_rules

FIGURE_8A = """\
0: rho<near; #1; #3
1: alpha>pos_small; v=0, phi=r_fast; #2
2: alpha<neg_small; v=0, phi=l_fast; v=fast, phi=0
3: alpha>pos_small; v=slow, phi=r_fast; #4
4: alpha<neg_small; v=slow, phi=l_fast; v=fast, phi=0
"""

SENSORS_CLEAR = {f"ir{i}": math.inf for i in range(8)}


def program(text: str, **kwargs):
    result = compile_rules(text, "t.rules", **kwargs)
    assert result.program is not None, [str(d) for d in result.diagnostics]
    return result.program


def goal_inputs(rho: float, alpha: float, beta: float = 0.0) -> dict[str, float]:
    return {"rho": rho, "alpha": alpha, "beta": beta, "v": 0.0, "phi": 0.0}


def test_true_condition_takes_the_third_part():
    p = program("0: ir0<close; v=slow, phi=r_slow; v=fast")
    assert p.evaluate({"ir0": 20}) == Decision(40.0, 30.0, False, (0,), 0)


def test_false_condition_takes_the_fourth_part():
    p = program("0: ir0<close; v=slow, phi=r_slow; v=fast")
    assert p.evaluate({"ir0": 80}) == Decision(100.0, 0.0, False, (0,), 0)


def test_all_tests_of_a_condition_must_hold():
    p = program("0: ir0<close, ir1<close; v=0; v=fast")
    assert p.evaluate({"ir0": 20, "ir1": 20}).v == 0
    assert p.evaluate({"ir0": 20, "ir1": 90}).v == 100
    assert p.evaluate({"ir0": 90, "ir1": 20}).v == 100


def test_a_jump_continues_at_that_rule_and_the_trace_shows_the_path():
    d = program(FIGURE_8A, level="goal").evaluate(goal_inputs(rho=500, alpha=-10))
    assert (d.v, d.phi, d.silent) == (40.0, -90.0, False)
    assert d.visited == (0, 3, 4) and d.fired == 4


def test_figure_8a_turns_on_the_spot_near_the_goal_and_goes_straight_when_facing_it():
    p = program(FIGURE_8A, level="goal")
    assert p.evaluate(goal_inputs(rho=50, alpha=30))[:2] == (0.0, 90.0)  # goal right: turn right
    assert p.evaluate(goal_inputs(rho=50, alpha=-30))[:2] == (0.0, -90.0)
    assert p.evaluate(goal_inputs(rho=50, alpha=2)) == Decision(100.0, 0.0, False, (0, 1, 2), 2)


def test_a_false_condition_without_fourth_part_is_silent():
    p = program("0: ir2<close; v=0, phi=r_fast")
    d = p.evaluate({"ir2": math.inf})
    assert d.silent and d.fired is None and d.visited == (0,)
    assert (d.v, d.phi) == (0.0, 0.0)


def test_silence_after_a_jump_reports_the_whole_path():
    p = program("0: ir0<far; #1\n1: ir1<close; v=0")
    assert p.evaluate({"ir0": 10, "ir1": 99}) == Decision(0.0, 0.0, True, (0, 1), None)


def test_an_omitted_output_is_zero():
    p = program("0: ir0<far; phi=r_fast; v=slow")
    assert p.evaluate({"ir0": 10})[:2] == (0.0, 90.0)
    assert p.evaluate({"ir0": 99})[:2] == (40.0, 0.0)


def test_evaluation_starts_at_the_lowest_number_wherever_it_stands():
    p = program("7: ir0<far; v=fast\n2: ir1<far; #7; v=0")
    assert p.start == 2
    assert p.evaluate({"ir0": 10, "ir1": 10}).visited == (2, 7)


def test_nothing_seen_is_infinitely_far_beyond_every_named_distance():
    p = program("0: ir0<far; v=0; v=fast")
    assert p.evaluate({"ir0": math.inf}).v == 100


@pytest.mark.parametrize(("op", "results"), [
    ("<", (True, False, False)), (">", (False, False, True)), ("<=", (True, True, False)),
    (">=", (False, True, True)), ("=", (False, True, False)), ("!=", (True, False, True)),
])
def test_each_operator_compares_as_written(op, results):
    p = program(f"0: rho{op}100; v=1; v=0")
    got = tuple(p.evaluate({"rho": rho}).v == 1 for rho in (99, 100, 101))
    assert got == results


def test_negative_and_decimal_numbers():
    p = program("0: alpha<-2.5; v=12.5, phi=-30; v=0")
    assert p.evaluate({"alpha": -3})[:2] == (12.5, -30.0)
    assert p.evaluate({"alpha": -2.5})[:2] == (0.0, 0.0)


def test_the_current_command_can_be_read_for_smooth_rules():
    p = program("0: v<slow; v=slow; #1\n1: phi>straight; v=fast, phi=straight; v=fast, phi=r_slow")
    assert p.evaluate({"v": 0, "phi": 0})[:2] == (40.0, 0.0)
    assert p.evaluate({"v": 50, "phi": 10})[:2] == (100.0, 0.0)
    assert p.evaluate({"v": 50, "phi": 0})[:2] == (100.0, 30.0)


def test_a_word_means_the_number_of_the_category_of_its_variable():
    # `near` is 30 mm for a sensor, 100 mm for the goal distance
    p = program("0: ir0<near; v=1; #1\n1: rho<near; v=2; v=3")
    assert p.evaluate({"ir0": 50, "rho": 50}).v == 2
    assert p.evaluate({"ir0": 20, "rho": 500}).v == 1
    assert p.evaluate({"ir0": 50, "rho": 150}).v == 3


def test_changing_a_named_value_changes_the_result_without_reparsing():
    p = program("0: ir0<close; v=0; v=fast")
    assert p.evaluate({"ir0": 45}).v == 0
    wider = p.rebind(DEFAULT_NAMES.with_value("ir", "close", 40).with_value("v", "fast", 120))
    assert wider.syntax is p.syntax  # the same parsed text
    assert wider.evaluate({"ir0": 45}).v == 120
    assert p.evaluate({"ir0": 45}).v == 0  # the old program is untouched


def test_the_program_lists_the_inputs_it_needs_before_any_tick():
    p = program(FIGURE_8A)
    assert p.reads == {"rho", "alpha"}
    assert p.missing_inputs(["alpha", "ir0"]) == {"rho"}


def test_a_missing_input_at_tick_time_is_a_clear_error_not_a_key_error():
    p = program(FIGURE_8A)
    with pytest.raises(MissingInputError, match=r"rule 0 reads `rho`, but the inputs have no"):
        p.evaluate({"alpha": 0})
    assert not issubclass(MissingInputError, KeyError)


def test_nan_inputs_fail_every_test():
    p = program("0: ir0<far; v=0; v=fast\n")
    assert p.evaluate({"ir0": math.nan}).v == 100


def test_a_long_chain_visits_every_rule_in_order():
    text = "\n".join(f"{i}: ir0<{i}; v={i}; #{i + 1}" for i in range(49)) + "\n49: ir0<0; v=0"
    d = program(text).evaluate({"ir0": 1000})
    assert d.visited == tuple(range(50)) and d.silent


def test_programs_with_the_same_rules_are_equal_whatever_their_layout():
    a = program("0: ir0<far; v=0, phi=1; #1 // x\n1: ir1<5.0; v=1")
    b = program("// other comments\n0:ir0<far;phi=1,v=0;#1\n\n1: ir1<5; v=1")
    assert a == b and hash(a) == hash(b)
    assert a != program("0: ir0<far; v=0, phi=1; #1\n1: ir1<5; v=2")
    assert a != a.rebind(DEFAULT_NAMES.with_value("ir", "far", 55))


def test_rule_lookup_gives_the_line_for_the_gui():
    p = program("// c\n\n0: ir0<far; #4\n4: ir1<far; v=0")
    assert p.rule(4).span.line == 4 and p.rule(0).span.line == 3
