"""The canonical writer: conditions keep their meaning with the fewest parentheses,
comments stay, and any accepted text formats to text that reads back equal."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from exmor.fuzzy import compile_fcl, format_fcl
from exmor.fuzzy import syntax as s
from exmor.fuzzy.formatter import format_condition
from exmor.fuzzy.parser import parse
from exmor.language.text import format_number

from .golden import EXAMPLES, VALID

TEMPLATE = """FUNCTION_BLOCK f
VAR_INPUT a : REAL; b : REAL; END_VAR
VAR_OUTPUT phi : REAL; END_VAR
FUZZIFY a TERM lo := (0, 1) (100, 0); TERM hi := (0, 0) (100, 1); END_FUZZIFY
FUZZIFY b TERM lo := (0, 1) (100, 0); TERM hi := (0, 0) (100, 1); END_FUZZIFY
DEFUZZIFY phi TERM r := 90; END_DEFUZZIFY
RULEBLOCK r {and_} RULE 1 : IF {condition} THEN phi IS r; END_RULEBLOCK
END_FUNCTION_BLOCK
""".replace("a : REAL; b : REAL;", "ir0 : REAL; ir1 : REAL;").replace(
    "FUZZIFY a", "FUZZIFY ir0").replace("FUZZIFY b", "FUZZIFY ir1")

def _test(variable: str, term: str, negated: bool) -> s.Is:
    return s.Is(s.Name(variable), s.Name(term), negated)


tests = st.builds(_test, st.sampled_from(["ir0", "ir1"]), st.sampled_from(["lo", "hi"]),
                  st.booleans())
conditions = st.recursive(
    tests,
    lambda inner: st.one_of(st.builds(s.Not, inner), st.builds(s.And, inner, inner),
                            st.builds(s.Or, inner, inner)),
    max_leaves=8)


@settings(max_examples=300, deadline=None, database=None)
@given(conditions, st.sampled_from(["", "AND : PROD;"]),
       st.floats(0, 100), st.floats(0, 100))
def test_a_formatted_condition_reads_back_to_the_same_tree_and_strength(condition, and_, x,
                                                                        y):
    text = TEMPLATE.format(condition=format_condition(condition), and_=and_)
    result = compile_fcl(text, "f.fcl")
    assert result.program is not None, [d.render() for d in result.diagnostics]
    (rule,) = result.program.syntax.rules
    assert rule.condition == condition
    strength = result.program.evaluate({"ir0": x, "ir1": y}).strengths[0]
    # equal up to rounding: a AND (b AND c) may multiply in another order than written
    assert strength == pytest.approx(_reference(condition, {"ir0": x, "ir1": y}, and_ != ""),
                                     abs=1e-12)


def _reference(node, values, prod):
    if isinstance(node, s.Is):
        x = values[node.variable.text] / 100
        mu = x if node.term.text == "hi" else 1 - x
        return 1 - mu if node.negated else mu
    if isinstance(node, s.Not):
        return 1 - _reference(node.operand, values, prod)
    a, b = _reference(node.left, values, prod), _reference(node.right, values, prod)
    if isinstance(node, s.And):
        return a * b if prod else min(a, b)
    return a + b - a * b if prod else max(a, b)


def test_parentheses_only_where_the_meaning_needs_them():
    a, b, c = (s.Is(s.Name("ir0"), s.Name(t)) for t in ("p", "q", "r"))
    assert format_condition(s.Or(s.And(a, b), c)) == "ir0 IS p AND ir0 IS q OR ir0 IS r"
    assert format_condition(s.And(a, s.Or(b, c))) == "ir0 IS p AND (ir0 IS q OR ir0 IS r)"
    assert format_condition(s.And(a, s.And(b, c))) == "ir0 IS p AND (ir0 IS q AND ir0 IS r)"
    assert format_condition(s.Not(s.And(a, b))) == "NOT (ir0 IS p AND ir0 IS q)"
    assert format_condition(s.Not(s.Not(a))) == "NOT NOT ir0 IS p"


def test_numbers_are_written_in_their_shortest_exact_form():
    assert [format_number(x) for x in (5.0, -2.5, 0.001, 1.5e3, -0.0, 1e-7)] == [
        "5", "-2.5", "0.001", "1500", "0", "0.0000001"]


def test_every_comment_survives_formatting():
    for path in sorted(VALID.glob("*.fcl")) + sorted(EXAMPLES.glob("*.fcl")):
        text = path.read_text(encoding="utf-8")
        _, _, before = parse(text, path.name)
        _, _, after = parse(format_fcl(compile_fcl(text, path.name).program), path.name)
        assert [c.text.rstrip() for c in before] == [c.text for c in after], path.name


def test_windows_line_ends_and_a_byte_order_mark_read_as_plain_text():
    text = (VALID / "minimal.fcl").read_text(encoding="utf-8")
    windows = "\ufeff" + text.replace("\n", "\r\n")
    result = compile_fcl(windows, "minimal.fcl")
    assert result.diagnostics == ()
    assert format_fcl(result.program) == (VALID / "minimal.expected").read_text("utf-8")
    broken = compile_fcl(windows.replace("50,0", "50,x"), "minimal.fcl")
    assert [d.render() for d in broken.diagnostics] == [
        "minimal.fcl:5:33: error: expected a membership degree (a number from 0 to 1), "
        "found `x`"]


def _shorthand(kind: str, numbers: list[float]) -> str:
    """Valid numbers for `kind` from any four: sorted feet, positive widths."""
    a, b, c, d = sorted(numbers)
    if kind == "TRIAN":
        return f"trian {a!r} {b!r} {d + 1!r}"
    if kind == "TRAPE":
        return f"Trape {a!r} {b!r} {c!r} {d + 1!r}"
    if kind == "GAUSS":
        return f"GAUSS {b!r} {abs(c - a) + 0.5!r}"
    if kind == "GBELL":
        return f"gbell {abs(d - a) + 0.25!r} {abs(b) % 5 + 0.5!r} {c!r}"
    return f"sigm {(a - d - 0.5) / 50!r} {b!r}"


@settings(max_examples=200, deadline=None, database=None)
@given(st.sampled_from(["TRIAN", "TRAPE", "GAUSS", "GBELL", "SIGM"]),
       st.lists(st.floats(0, 100).map(lambda x: round(x, 3)), min_size=4, max_size=4),
       st.floats(0, 100))
def test_a_shorthand_formats_in_capitals_and_reads_back_to_the_same_shape(kind, numbers, x):
    term = _shorthand(kind, numbers)
    text = TEMPLATE.format(condition="ir0 IS lo", and_="").replace(
        "FUZZIFY ir0 TERM lo := (0, 1) (100, 0);",
        f"FUZZIFY ir0 RANGE := (0 .. 101); TERM lo := {term};")
    result = compile_fcl(text, "f.fcl")
    assert result.program is not None, [d.render() for d in result.diagnostics]
    formatted = format_fcl(result.program)
    assert f"TERM lo := {kind} " in formatted
    again = compile_fcl(formatted, "f.fcl").program
    assert again == result.program and again.model == result.program.model
    assert again.evaluate({"ir0": x, "ir1": 0.0}).strengths == \
        result.program.evaluate({"ir0": x, "ir1": 0.0}).strengths
    assert format_fcl(again) == formatted
