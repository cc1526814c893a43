"""Reading FCL: case, numbers, names, and that no text whatever makes the reader raise."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from exmor.fuzzy import compile_fcl

from .golden import VALID

BASE = (VALID / "minimal.fcl").read_text(encoding="utf-8")


def test_keywords_are_read_in_any_case_names_are_not():
    mixed = BASE.replace("function_block", "Function_Block").replace("var_input", "VAR_input")
    assert compile_fcl(mixed, "m.fcl").diagnostics == ()
    renamed = BASE.replace("term near", "term Near")
    assert [d.render() for d in compile_fcl(renamed, "m.fcl").diagnostics] == [
        "m.fcl:7:33: error: `ir2` has no term `near` (did you mean `Near`? its terms are "
        "Near)"]


def test_numbers_may_have_a_sign_a_fraction_and_an_exponent():
    text = BASE.replace("(0,1)(50,0)", "(+0,1.0)(0.5E2,0)").replace("right:=90", "right:=9e1")
    program = compile_fcl(text, "m.fcl").program
    shape = program.model.inputs[0].terms[0]
    assert shape.xs == (0.0, 50.0) and shape.mus == (1.0, 0.0)
    assert program.model.outputs[0].terms[0].xs == (90.0,)


def test_numbers_lie_between_minus_and_plus_1e9_and_no_nearer_0_than_1e_minus_9():
    # `1E309` (infinite) passed the check and stopped the run ("v=inf"); a RANGE of
    # ±1E300 overflowed while drawing the shapes (phi=nan); `1E-5000` read as 0; and the
    # formatter's digits-only form of 1E308 (309 digits) no longer read back
    for ok in ("1E9", "-1E9", "1.5E-9", "0", "-0", "0.000"):
        program = compile_fcl(BASE.replace("right:=90", f"right:={ok}"), "m.fcl").program
        assert program is not None, ok
    for bad, size in (("1E309", "large"), ("1000000001", "large"), ("-1E300", "large"),
                      ("1E-10", "small"), ("1E-5000", "small"), ("-0.0000000001", "small")):
        result = compile_fcl(BASE.replace("right:=90", f"right:={bad}"), "m.fcl")
        assert [d.render() for d in result.diagnostics] == [
            f"m.fcl:6:27: error: the number `{bad}` is too {size} (numbers lie between -1E9 "
            "and 1E9, and none but 0 is nearer 0 than 1E-9)"], bad


def test_an_equals_sign_in_a_test_asks_for_is():
    # the lexer's hint for `=` ("FCL assigns with `:=`") was the wrong fix in a condition
    result = compile_fcl(BASE.replace("if ir2 is near", "if ir2 = near"), "m.fcl")
    assert [d.render() for d in result.diagnostics] == [
        "m.fcl:7:30: error: expected `IS` after `ir2`, found `=` (a test reads `ir2 IS` and "
        "a term)"]


def test_comments_of_both_kinds_are_skipped_anywhere_between_tokens():
    text = BASE.replace("ir2:real;", "ir2 (* the front *) : // left\n real;")
    assert compile_fcl(text, "m.fcl").diagnostics == ()


def _with_condition(condition: str) -> str:
    return BASE.replace("if ir2 is near then", f"if {condition} then")


def test_a_condition_nests_at_most_30_deep_and_has_at_most_100_tests():
    # generated files (NOT 199 times, a thousand tests in a row) ran the checker and the
    # compiled rules past Python's recursion and nesting limits: a traceback, and in
    # `exmor compare` no ranking at all
    assert compile_fcl(_with_condition("not " * 30 + "ir2 is near"), "m.fcl").program
    assert compile_fcl(_with_condition(" and ".join(["ir2 is near"] * 100)), "m.fcl").program
    assert compile_fcl(_with_condition("(" * 30 + "ir2 is near" + ")" * 30), "m.fcl").program
    deep = compile_fcl(_with_condition("not " * 199 + "ir2 is near"), "m.fcl")
    assert [d.render() for d in deep.diagnostics] == [
        "m.fcl:7:146: error: a condition nested more than 30 deep (NOT and parentheses) is "
        "not supported (NOT NOT cancels out; split the rest over several rules)"]
    long = compile_fcl(_with_condition(" or ".join(["ir2 is near"] * 1000)), "m.fcl")
    assert [d.render() for d in long.diagnostics] == [
        "m.fcl:7:1526: error: a condition of more than 100 tests is not supported (split it "
        "over several rules)"]
    mixed = compile_fcl(_with_condition("not (" * 16 + "ir2 is near" + ")" * 16), "m.fcl")
    assert [d.code for d in mixed.diagnostics] == ["not-supported"]


words = st.sampled_from(["FUNCTION_BLOCK", "END_FUNCTION_BLOCK", "VAR_INPUT", "END_VAR",
                         "FUZZIFY", "TERM", "RULE", "IF", "THEN", "IS", "NOT", "AND", "ir0",
                         "near", ":=", ":", ";", ",", "(", ")", "..", "1", "-2.5", "(*",
                         "*)", "//", "\n", " ", "@", "RULEBLOCK", "DEFUZZIFY", "phi", "/*",
                         "*/", "/", "trian", "TRAPE", "gauss", "GBELL", "sigm", "dsigm"])


@settings(max_examples=300, deadline=None, database=None)
@given(st.lists(words, max_size=60).map(" ".join))
def test_no_text_makes_the_reader_raise(text):
    result = compile_fcl(text, "junk.fcl", level="avoid")
    assert result.program is not None or any(d.is_error for d in result.diagnostics)
    for d in result.diagnostics:
        assert d.render().startswith("junk.fcl")


@settings(max_examples=200, deadline=None, database=None)
@given(st.integers(0, len(BASE) - 1), st.text(max_size=3))
def test_a_damaged_valid_file_gives_a_program_or_errors_never_an_exception(at, junk):
    result = compile_fcl(BASE[:at] + junk + BASE[at:], "m.fcl", level="avoid")
    assert result.program is not None or result.errors
