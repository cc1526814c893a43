"""Files written for jFuzzyLogic: `/* */` comments and the shorthand terms TRIAN, TRAPE,
GAUSS, GBELL and SIGM. scikit-fuzzy's membership generators are the reference for every
shape, on grids and at single points; whole controllers that use them are compared with
scikit-fuzzy in test_against_skfuzzy.py (the files in valid/)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from skfuzzy import membership as skm

from exmor.behaviours.controllers import FuzzyController
from exmor.fuzzy import FuzzySlot, compile_fcl, load_fcl
from exmor.fuzzy.model import Shape
from exmor.fuzzy.reference import SkfuzzySystem, reference_shape
from exmor.fuzzy.shapes import degree_function, sampled, turning_points
from exmor.language.names import DEFAULT_NAMES

from .golden import VALID

# (kind, parameters in jFuzzyLogic's order, scikit-fuzzy's degrees on a grid)
CASES = [
    ("TRIAN", (10.0, 40.0, 70.0), lambda x: skm.trimf(x, [10, 40, 70])),
    ("TRIAN", (0.0, 0.0, 50.0), lambda x: skm.trimf(x, [0, 0, 50])),  # vertical left side
    ("TRIAN", (20.0, 60.0, 60.0), lambda x: skm.trimf(x, [20, 60, 60])),  # vertical right
    ("TRAPE", (10.0, 30.0, 50.0, 90.0), lambda x: skm.trapmf(x, [10, 30, 50, 90])),
    ("TRAPE", (0.0, 0.0, 20.0, 45.0), lambda x: skm.trapmf(x, [0, 0, 20, 45])),
    ("TRAPE", (55.0, 85.0, 100.0, 100.0), lambda x: skm.trapmf(x, [55, 85, 100, 100])),
    ("TRAPE", (30.0, 30.0, 60.0, 60.0), lambda x: skm.trapmf(x, [30, 30, 60, 60])),
    ("GAUSS", (50.0, 12.0), lambda x: skm.gaussmf(x, 50, 12)),
    ("GAUSS", (-60.0, 0.5), lambda x: skm.gaussmf(x, -60, 0.5)),
    ("GBELL", (20.0, 3.0, 100.0), lambda x: skm.gbellmf(x, 20, 3, 100)),
    ("GBELL", (5.0, 0.5, 30.0), lambda x: skm.gbellmf(x, 5, 0.5, 30)),
    ("SIGM", (0.2, 35.0), lambda x: skm.sigmf(x, 35, 0.2)),  # scikit-fuzzy: (center, gain)
    ("SIGM", (-0.5, 60.0), lambda x: skm.sigmf(x, 60, -0.5)),
]
GRID = np.union1d(np.linspace(-100, 200, 3001), [0, 10, 20, 30, 35, 40, 45, 50, 55, 60, 70,
                                                 85, 90, 100])


def shape(kind: str, params: tuple[float, ...]) -> Shape:
    return Shape("t", turning_points(kind, params), (), kind, params)


@pytest.mark.parametrize("kind, params, reference", CASES,
                         ids=[f"{k} {' '.join(map(str, p))}" for k, p, _ in CASES])
def test_each_shape_matches_scikit_fuzzy_on_a_grid_and_point_by_point(kind, params,
                                                                      reference):
    expected = reference(GRID)
    np.testing.assert_allclose(sampled(shape(kind, params), GRID), expected,
                               rtol=0, atol=1e-12)
    degree = degree_function(shape(kind, params))
    np.testing.assert_allclose([degree(float(x)) for x in GRID], expected, rtol=0,
                               atol=1e-12)


@pytest.mark.parametrize("kind, params", [(k, p) for k, p, _ in CASES if k != "TRIAN"])
def test_no_shape_overflows_far_from_its_centre(kind, params):
    degree = degree_function(shape(kind, params))
    far = np.array([-1e300, -1e30, 1e30, 1e300])
    with np.errstate(over="raise", divide="raise", invalid="raise"):  # underflow is 0
        values = [degree(float(x)) for x in far]
        on_grid = sampled(shape(kind, params), far)
    assert all(0.0 <= v <= 1.0 and math.isfinite(v) for v in values)
    np.testing.assert_allclose(on_grid, values, atol=1e-12)


TIPPER = VALID / "jfuzzylogic_tipper.fcl"
NOTHING = {"ir2": math.inf, "ir3": math.inf}


def test_the_jfuzzylogic_style_tipper_loads_and_steers_away():
    result = load_fcl(TIPPER, level="avoid")
    assert result.diagnostics == ()
    program = result.program
    assert [t.kind for t in program.model.inputs[0].terms] == ["TRAPE", "TRIAN", "TRAPE"]
    assert program.evaluate(NOTHING).silent  # nothing ahead: the levels below drive
    left_blocked = program.evaluate({"ir2": 15.0, "ir3": math.inf})
    assert left_blocked.fired == "R1" and left_blocked.phi == pytest.approx(60.0, abs=0.5)
    right_blocked = program.evaluate({"ir2": math.inf, "ir3": 15.0})
    assert right_blocked.fired == "R2" and right_blocked.phi == pytest.approx(-60.0, abs=0.5)
    both = program.evaluate({"ir2": 10.0, "ir3": 10.0})
    assert both.fired == "R4" and both.phi > 70
    controller = FuzzyController.from_file(TIPPER, level="avoid")
    assert controller.decide(NOTHING | {f"ir{i}": math.inf for i in range(8)}) is None


@pytest.mark.parametrize("ir2, ir3", [(15, math.inf), (math.inf, 15), (10, 10), (40, 60),
                                      (50, 30), (70, 90), (0, 100)])
def test_the_tipper_agrees_with_a_scikit_fuzzy_control_system(ir2, ir3):
    program = load_fcl(TIPPER, level="avoid").program
    inputs = {"ir2": float(ir2), "ir3": float(ir3)}
    native = SkfuzzySystem(program).outputs(inputs)
    assert program.evaluate(inputs).phi == pytest.approx(native["phi"], abs=0.5)


NARROW = """FUNCTION_BLOCK narrow
VAR_INPUT ir0 : REAL; END_VAR
VAR_OUTPUT phi : REAL; END_VAR
FUZZIFY ir0 RANGE := (0 .. 100); TERM near := SIGM -0.3 40; END_FUZZIFY
DEFUZZIFY phi RANGE := (-90 .. 90);
    TERM a := GAUSS 10.3 0.2; TERM b := GBELL 0.4 2 -70.1; METHOD : COG; END_DEFUZZIFY
RULEBLOCK r RULE 1 : IF ir0 IS near THEN phi IS a; RULE 2 : IF ir0 IS NOT near THEN phi IS b;
END_RULEBLOCK
END_FUNCTION_BLOCK
"""


def test_a_curve_narrower_than_the_grid_step_is_still_followed():
    """401 samples over 180 deg are 0.45 deg apart; a GAUSS of sigma 0.2 lies between two
    of them unless the grid samples across it."""
    program = compile_fcl(NARROW, "narrow.fcl").program
    a, b = program.model.outputs[0].terms
    fine = np.linspace(-90, 90, 1_000_001)
    for x in (0.0, 30.0, 40.0, 45.0, 60.0):
        trace = program.evaluate({"ir0": x})
        mu = np.fmax(np.fmin(trace.strengths[0], reference_shape(a, fine)),
                     np.fmin(trace.strengths[1], reference_shape(b, fine)))
        assert trace.phi == pytest.approx(float(fine @ mu / mu.sum()), abs=0.1), x


def test_named_values_in_a_shorthand_move_it_and_out_of_order_names_are_refused():
    slot = FuzzySlot(level="avoid")
    assert slot.replace((VALID / "curves.fcl").read_text(encoding="utf-8"), "curves.fcl") == []
    near = slot.current.model.inputs[1].terms[0]
    assert near.params == (0.0, 0.0, DEFAULT_NAMES.value("ir", "near"),
                           DEFAULT_NAMES.value("ir", "far"))
    assert slot.set_names(DEFAULT_NAMES.with_value("ir", "far", 90)) == []
    assert slot.current.model.inputs[1].terms[0].params[3] == 90.0
    problems = slot.set_names(DEFAULT_NAMES.with_value("ir", "far", 10))
    assert [d.render() for d in problems] == [
        "curves.fcl:19:18: error: TRAPE needs a <= b <= c <= d, got 0 0 `near` (30) `far` "
        "(10) (TRAPE a b c d: the feet a and d, the top from b to c)"]
    assert slot.current.model.inputs[1].terms[0].params[3] == 90.0


def test_without_a_range_the_feet_of_trian_and_trape_span_it():
    text = (VALID / "minimal.fcl").read_text(encoding="utf-8")
    assert "(0,1)(50,0)" in text
    program = compile_fcl(text.replace("(0,1)(50,0)", "trian 10 25 60"), "m.fcl").program
    assert (program.model.inputs[0].low, program.model.inputs[0].high) == (10.0, 60.0)


@pytest.mark.parametrize("comment", ["/* one line */", "/* over\n two lines */",
                                     "/* (* holds the other kind *) */", "(* /* and back */ *)",
                                     "/**/", "/* // not a line comment */"])
def test_every_comment_style_is_skipped_between_tokens(comment):
    text = (VALID / "minimal.fcl").read_text(encoding="utf-8")
    assert "ir2:real;" in text
    commented = text.replace("ir2:real;", f"ir2 {comment} : real;")
    assert compile_fcl(commented, "m.fcl").diagnostics == ()


def test_an_unclosed_c_comment_names_its_end_and_where_it_began():
    text = (VALID / "minimal.fcl").read_text(encoding="utf-8")
    result = compile_fcl(text.replace("ir2:real;", "ir2 /* the front : real;"), "m.fcl")
    assert [d.render() for d in result.diagnostics] == [
        "m.fcl:3:15: error: this comment has no end (close it with `*/`)"]


def test_a_slash_alone_is_a_bad_character_that_names_the_comment_styles():
    text = (VALID / "minimal.fcl").read_text(encoding="utf-8")
    result = compile_fcl(text.replace("ir2:real;", "ir2 / : real;"), "m.fcl")
    assert [d.render() for d in result.diagnostics] == [
        "m.fcl:3:15: error: unexpected character `/` (comments are `(* … *)`, `/* … */` or "
        "`//`)"]


def test_an_output_curve_without_a_range_gives_one_error_that_says_what_to_add():
    text = """FUNCTION_BLOCK x
VAR_INPUT ir2 : REAL; END_VAR
VAR_OUTPUT phi : REAL; END_VAR
FUZZIFY ir2 TERM near := trian 0 25 50; END_FUZZIFY
DEFUZZIFY phi TERM r := gauss 30 10; END_DEFUZZIFY
RULEBLOCK r RULE 1 : IF ir2 IS near THEN phi IS r; END_RULEBLOCK
END_FUNCTION_BLOCK
"""
    assert [d.render() for d in compile_fcl(text, "x.fcl").diagnostics] == [
        "x.fcl:5:25: error: `phi` has no RANGE, and the GAUSS term `r` has no ends to stand "
        "for one (give it a RANGE := (a .. b))"]
    fixed = text.replace("TERM r", "RANGE := (-90 .. 90); TERM r")
    assert compile_fcl(fixed, "x.fcl").diagnostics == ()
