"""The evaluator against numbers worked out by hand: fuzzification, operators,
activation, accumulation, every defuzzification method, DEFAULT and NC, and inputs."""

from __future__ import annotations

import math

import pytest

from exmor.fuzzy import NonFiniteInputError, compile_fcl
from exmor.fuzzy.shapes import membership
from exmor.language import MissingInputError

INF = math.inf


def controller(rules: str, *, phi_terms: str = "TERM t := (0, 0) (30, 1) (90, 0);",
               method: str = "COG", block: str = "", extra_inputs: str = "",
               default: str = "", range_: str = "RANGE := (0 .. 90);"):
    """A controller on ir0 (terms near, far) and ir1 (term near) that sets phi."""
    text = f"""
FUNCTION_BLOCK test
VAR_INPUT
    ir0 : REAL;
    ir1 : REAL;
    {extra_inputs}
END_VAR
VAR_OUTPUT
    phi : REAL;
END_VAR
FUZZIFY ir0
    RANGE := (0 .. 100);
    TERM near := (20, 1) (60, 0);
    TERM far := (20, 0) (60, 1);
END_FUZZIFY
FUZZIFY ir1
    TERM near := (20, 1) (60, 0);
END_FUZZIFY
DEFUZZIFY phi
    {range_}
    {phi_terms}
    METHOD : {method};
    {default}
END_DEFUZZIFY
RULEBLOCK r
    {block}
    {rules}
END_RULEBLOCK
END_FUNCTION_BLOCK
"""
    result = compile_fcl(text, "test.fcl")
    assert result.program is not None, [d.render() for d in result.diagnostics]
    return result.program


def run(program, ir0=INF, ir1=INF, **more):
    return program.evaluate({"ir0": ir0, "ir1": ir1, **more})


# -- fuzzification -------------------------------------------------------------------------

def test_a_term_is_linear_between_its_points_and_flat_beyond_them():
    xs, mus = (10.0, 20.0, 40.0), (0.2, 1.0, 0.0)
    assert membership(0.0, xs, mus) == 0.2
    assert membership(15.0, xs, mus) == pytest.approx(0.6)
    assert membership(20.0, xs, mus) == 1.0
    assert membership(35.0, xs, mus) == pytest.approx(0.25)
    assert membership(99.0, xs, mus) == 0.0


def test_inputs_are_clipped_to_the_range_and_infinity_is_its_top():
    program = controller("RULE 1 : IF ir0 IS far THEN phi IS t;")
    trace = run(program, ir0=INF, ir1=INF)
    assert dict(trace.inputs) == {"ir0": 100.0, "ir1": 60.0}  # ir1: the span of its terms
    assert run(program, ir0=-5.0).inputs[0] == ("ir0", 0.0)
    assert run(program, ir0=250.0).strengths == (1.0,)


@pytest.mark.parametrize("bad", [math.nan, -INF])
def test_nan_and_minus_infinity_are_refused_with_the_variable_named(bad):
    program = controller("RULE 1 : IF ir0 IS far THEN phi IS t;")
    with pytest.raises(NonFiniteInputError, match="input `ir1` is"):
        run(program, ir0=30.0, ir1=bad)


def test_infinity_is_refused_where_it_means_nothing():
    text = """FUNCTION_BLOCK g VAR_INPUT rho : REAL; END_VAR VAR_OUTPUT v : REAL; END_VAR
    FUZZIFY rho TERM far := (0, 0) (300, 1); END_FUZZIFY
    DEFUZZIFY v TERM fast := 100; END_DEFUZZIFY
    RULEBLOCK r RULE 1 : IF rho IS far THEN v IS fast; END_RULEBLOCK END_FUNCTION_BLOCK"""
    program = compile_fcl(text, "g.fcl").program
    assert program.evaluate({"rho": 150.0}).v == 100.0
    with pytest.raises(NonFiniteInputError, match="only a sensor distance may be infinite"):
        program.evaluate({"rho": INF})


def test_a_missing_input_is_a_missing_input_error():
    program = controller("RULE 1 : IF ir0 IS far THEN phi IS t;")
    with pytest.raises(MissingInputError, match="`ir1`"):
        program.evaluate({"ir0": 3.0})


def test_aggregates_read_the_nearest_or_the_farthest_and_aliases_read_one_variable():
    text = """FUNCTION_BLOCK a
    VAR_INPUT left : REAL; widest : REAL; turning : REAL; END_VAR
    VAR_OUTPUT phi : REAL; END_VAR
    AGGREGATE left := MIN(ir0, ir1, ir2); widest := MAX(ir0, ir1); turning := phi;
    END_AGGREGATE
    FUZZIFY left RANGE := (0 .. 100); TERM near := (0, 1) (100, 0); END_FUZZIFY
    FUZZIFY widest RANGE := (0 .. 100); TERM near := (0, 1) (100, 0); END_FUZZIFY
    FUZZIFY turning RANGE := (-90 .. 90); TERM right := (0, 0) (90, 1); END_FUZZIFY
    DEFUZZIFY phi TERM r := 90; END_DEFUZZIFY
    RULEBLOCK r RULE 1 : IF left IS near AND widest IS near AND turning IS right
    THEN phi IS r; END_RULEBLOCK END_FUNCTION_BLOCK"""
    program = compile_fcl(text, "a.fcl").program
    assert program.reads == {"ir0", "ir1", "ir2", "phi"}
    trace = program.evaluate({"ir0": 40.0, "ir1": INF, "ir2": 25.0, "phi": 45.0})
    assert dict(trace.inputs) == {"left": 25.0, "widest": 100.0, "turning": 45.0}
    assert trace.strengths == (0.0,)  # widest is at the top: not near at all
    trace = program.evaluate({"ir0": 40.0, "ir1": 60.0, "ir2": 25.0, "phi": 45.0})
    assert trace.strengths == (pytest.approx(0.4),)  # min(0.75, 0.4, 0.5)


# -- operators ---------------------------------------------------------------------------

def test_and_min_or_max_not_and_is_not():
    program = controller("""
        RULE 1 : IF ir0 IS near AND ir1 IS near THEN phi IS t;
        RULE 2 : IF ir0 IS near OR ir1 IS near THEN phi IS t;
        RULE 3 : IF NOT ir0 IS near THEN phi IS t;
        RULE 4 : IF ir0 IS NOT near AND NOT (ir1 IS near) THEN phi IS t;""")
    trace = run(program, ir0=30.0, ir1=50.0)  # near: 0.75 and 0.25
    assert trace.strengths == pytest.approx((0.25, 0.75, 0.25, 0.25))


def test_and_prod_brings_or_asum():
    program = controller("""
        RULE 1 : IF ir0 IS near AND ir1 IS near THEN phi IS t;
        RULE 2 : IF ir0 IS near OR ir1 IS near THEN phi IS t;
        RULE 3 : IF ir0 IS near OR ir1 IS near OR ir0 IS far THEN phi IS t;""",
                         block="AND : PROD;")
    trace = run(program, ir0=30.0, ir1=50.0)
    assert trace.strengths == pytest.approx((0.1875, 0.8125, 1 - 0.25 * 0.75 * 0.75))


def test_with_weights_the_strength():
    program = controller("RULE 1 : IF ir0 IS near THEN phi IS t WITH 0.5;")
    assert run(program, ir0=30.0).strengths == (0.375,)


# -- defuzzification ---------------------------------------------------------------------
# The term t := (0,0) (30,1) (90,0) clipped at 0.5 rises to 0.5 at x = 15, stays there to
# x = 60 and falls to 0 at 90: area 33.75, centroid 125/3, half the area left of 41.25.
# COG and COA integrate on a grid that holds the terms' points but not the points where a
# cut crosses them, so they are exact to about 1e-4 here (the grid has 400 steps).
GRID = 1e-3

CLIP_HALF = {"ir0": 40.0}  # near: 0.5


def test_cog_of_a_clipped_triangle():
    program = controller("RULE 1 : IF ir0 IS near THEN phi IS t;")
    assert run(program, **CLIP_HALF).phi == pytest.approx(125 / 3, abs=GRID)
    assert run(program, ir0=10.0).phi == pytest.approx(40.0, abs=1e-9)  # (0+30+90)/3


def test_coa_splits_the_area_in_halves():
    program = controller("RULE 1 : IF ir0 IS near THEN phi IS t;", method="COA")
    assert run(program, **CLIP_HALF).phi == pytest.approx(41.25, abs=GRID)


@pytest.mark.parametrize("method, expected", [("LM", 15.0), ("RM", 60.0)])
def test_leftmost_and_rightmost_maximum_are_exact(method, expected):
    program = controller("RULE 1 : IF ir0 IS near THEN phi IS t;", method=method)
    assert run(program, **CLIP_HALF).phi == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("method", ["LM", "RM"])
def test_act_prod_scales_so_the_maximum_stays_at_the_peak(method):
    program = controller("RULE 1 : IF ir0 IS near THEN phi IS t;", method=method,
                         block="ACT : PROD;")
    assert run(program, **CLIP_HALF).phi == pytest.approx(30.0, abs=1e-12)


def test_act_prod_cog_of_a_scaled_triangle_is_the_triangles_centroid():
    program = controller("RULE 1 : IF ir0 IS near THEN phi IS t;", block="ACT : PROD;")
    assert run(program, **CLIP_HALF).phi == pytest.approx(40.0, abs=1e-9)


def test_cogs_averages_the_singletons_by_their_degrees():
    program = controller("""
        RULE 1 : IF ir0 IS near THEN phi IS left;
        RULE 2 : IF ir1 IS near THEN phi IS right;""",
                         phi_terms="TERM left := -90; TERM right := 30;", method="COGS",
                         range_="")
    trace = run(program, ir0=30.0, ir1=50.0)  # 0.75 and 0.25
    assert trace.phi == pytest.approx((0.75 * -90 + 0.25 * 30) / 1.0)


def test_accu_max_takes_the_strongest_rule_per_term_and_bsum_adds_them_bounded():
    rules = """RULE 1 : IF ir0 IS near THEN phi IS left;
               RULE 2 : IF ir1 IS near THEN phi IS left;
               RULE 3 : IF ir0 IS far THEN phi IS right;"""
    singletons = "TERM left := -90; TERM right := 30;"
    inputs = {"ir0": 40.0, "ir1": 40.0}  # near 0.5 twice, far 0.5
    most = controller(rules, phi_terms=singletons, method="COGS", range_="")
    assert run(most, **inputs).phi == pytest.approx((0.5 * -90 + 0.5 * 30) / 1.0)
    summed = controller(rules, phi_terms=singletons, method="COGS", range_="",
                        block="ACCU : BSUM;")
    assert run(summed, **inputs).phi == pytest.approx((1.0 * -90 + 0.5 * 30) / 1.5)


def test_bsum_of_clipped_terms_adds_point_by_point_and_caps_at_one():
    program = controller("""RULE 1 : IF ir0 IS near THEN phi IS t;
                            RULE 2 : IF ir1 IS near THEN phi IS t;""",
                         method="RM", block="ACCU : BSUM;")
    # two cuts at 0.5 add up to min(2 mu, 1): 1 wherever mu >= 0.5, i.e. from 15 to 60
    # (on the grid, within a step of 90/400: BSUM has no exact shortcut)
    assert run(program, ir0=40.0, ir1=40.0).phi == pytest.approx(60.0, abs=0.25)


# -- DEFAULT, NC, silence ----------------------------------------------------------------

def test_no_rule_firing_gives_the_default_and_silence():
    program = controller("RULE 1 : IF ir0 IS near THEN phi IS t;", default="DEFAULT := 7;")
    trace = run(program, ir0=INF)
    assert trace.silent and trace.fired is None and trace.visited == ()
    assert trace.phi == 7.0 and trace.defaulted == ("phi",)
    assert trace.strengths == (0.0,)


def test_the_default_default_is_zero():
    program = controller("RULE 1 : IF ir0 IS near THEN phi IS t;")
    assert run(program).phi == 0.0 and run(program).defaulted == ("phi",)


def test_nc_keeps_the_previous_value_and_zero_before_there_is_one():
    program = controller("RULE 1 : IF ir0 IS near THEN phi IS t;", default="DEFAULT := NC;")
    assert run(program).phi == 0.0
    assert program.evaluate({"ir0": INF, "ir1": INF}, {"phi": 33.0}).phi == 33.0


def test_the_trace_names_the_strongest_rule_and_every_rule_that_fired():
    program = controller("""
        RULE 3 : IF ir0 IS near THEN phi IS t;
        RULE 1 : IF ir1 IS near THEN phi IS t;
        RULE 2 : IF ir0 IS far THEN phi IS t;""")
    trace = run(program, ir0=30.0, ir1=INF)
    assert trace.rules == ("R3", "R1", "R2")
    assert trace.fired == "R3" and trace.visited == ("R3", "R2")
    assert trace.by_rule() == {"R3": 0.75, "R1": 0.0, "R2": 0.25}
    assert trace.strength("R2") == 0.25 and not trace.silent
    with pytest.raises(KeyError):
        trace.strength("R9")


def test_equal_strengths_name_the_first_rule_in_the_file():
    program = controller("""RULE 2 : IF ir0 IS near THEN phi IS t;
                            RULE 1 : IF ir0 IS far THEN phi IS t;""")
    assert run(program, ir0=40.0).fired == "R2"


def test_an_output_the_file_does_not_declare_is_zero():
    program = controller("RULE 1 : IF ir0 IS near THEN phi IS t;")
    trace = run(program, ir0=10.0)
    assert trace.v == 0.0 and trace.phi == pytest.approx(40.0)
