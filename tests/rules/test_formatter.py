"""Re-transformation: canonical text that parses back to an equal program, comments kept."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from exmor.language import DEFAULT_NAMES
from exmor.language.syntax import NameRef, Number
from exmor.language.text import format_number
from exmor.language.vocabulary import VARIABLES
from exmor.rules import compile_rules, format_program, format_rules
from exmor.rules.formatter import canonical_number_text
from exmor.rules.syntax import Act, Assignment, Blank, Comment, Jump, Rule
from exmor.rules.syntax import RulesFile
from exmor.rules.syntax import Test as Comparison  # named so that pytest does not collect it


def compiled(text: str):
    result = compile_rules(text, "t.rules")
    assert result.program is not None, [str(d) for d in result.diagnostics]
    return result.program


def test_comments_survive_formatting():
    text = "// head\n0: ir0<far; #1   // why\n\n\n// middle\n1: ir1<far; v=0\n"
    assert format_program(compiled(text)) == (
        "// head\n0: ir0<far; #1  // why\n\n// middle\n1: ir1<far; v=0\n")


def test_formatting_is_idempotent_on_messy_text():
    once = format_program(compiled("\n\n 3 :ir0 <= 12.50 ,ir1>far;phi=r_slow ,v=-0 ; #7\n"
                                   "7:ir2!=close;v=fast//end"))
    assert once == "3: ir0<=12.5, ir1>far; v=0, phi=r_slow; #7\n7: ir2!=close; v=fast  //end\n"
    assert format_program(compiled(once)) == once


def test_numbers_are_tidied_but_never_changed():
    assert [canonical_number_text(t) for t in ("007", "1.50", "-0.0", "-0", "0.10", "12")] == [
        "7", "1.5", "0", "0", "0.1", "12"]
    assert [format_number(x) for x in (5.0, -2.5, 1e-5, 0.0, -0.0, 1e20)] == [
        "5", "-2.5", "0.00001", "0", "0", "100000000000000000000"]


# -- property: any well-formed program survives format → parse ----------------------------

_WORDS = {cat: sorted(DEFAULT_NAMES.names(cat)) for cat in DEFAULT_NAMES.categories}
_OPS = ("<", ">", "<=", ">=", "=", "!=")
_comment_text = st.text(st.characters(blacklist_categories=("Cs", "Cc", "Zl", "Zp")),
                        max_size=20).map(lambda s: s.rstrip())


def _value(category: str) -> st.SearchStrategy[Number | NameRef]:
    numbers = st.one_of(st.integers(-10_000, 10_000).map(float),
                        st.floats(-10_000, 10_000, allow_nan=False).map(lambda x: round(x, 4)))
    return st.one_of(numbers.map(lambda x: Number(x)),
                     st.sampled_from(_WORDS[category]).map(NameRef))


# Built once: a strategy made inside a draw is validated afresh on every draw, which took
# most of this test's time.
_VALUES = {cat: _value(cat) for cat in DEFAULT_NAMES.categories}
_VARIABLE_NAMES = st.sampled_from(sorted(VARIABLES))
_OP = st.sampled_from(_OPS)
_OUTPUTS = st.sampled_from([("v",), ("phi",), ("v", "phi"), ("phi", "v")])
_RULE_NUMBERS = st.sets(st.integers(0, 500), min_size=1, max_size=12)
_MAYBE_COMMENT = st.one_of(st.none(), _comment_text)
_BETWEEN_RULES = st.lists(st.one_of(st.just(Blank()), _comment_text.map(Comment)), max_size=2)


@st.composite
def _test(draw) -> Comparison:
    variable = draw(_VARIABLE_NAMES)
    return Comparison(variable, draw(_OP), draw(_VALUES[VARIABLES[variable].category]))


@st.composite
def _act(draw) -> Act:
    return Act(tuple(Assignment(o, draw(_VALUES[o])) for o in draw(_OUTPUTS)))


_ACT = _act()
_TESTS = st.lists(_test(), min_size=1, max_size=3)


@st.composite
def programs(draw) -> RulesFile:
    numbers = sorted(draw(_RULE_NUMBERS))
    items: list = []
    for i, number in enumerate(numbers):
        later = numbers[i + 1:]
        if later:
            jump = st.integers(0, len(later) - 1).map(lambda k, later=later: Jump(later[k]))
            outcome = st.one_of(_ACT, jump)
        else:
            outcome = _ACT
        otherwise = draw(st.one_of(st.none(), outcome))
        rule = Rule(number, tuple(draw(_TESTS)), draw(outcome), otherwise,
                    draw(_MAYBE_COMMENT))
        items += draw(_BETWEEN_RULES)
        items.append(rule)
    order = draw(st.permutations(items)) if draw(st.booleans()) else items
    return RulesFile("gen.rules", tuple(order))


@settings(max_examples=300, suppress_health_check=[HealthCheck.too_slow])
@given(programs())
def test_formatted_text_parses_to_an_equal_program_and_formats_the_same(syntax):
    text = format_rules(syntax)
    result = compile_rules(text, "gen.rules")
    errors = [str(d) for d in result.diagnostics if d.is_error]
    assert not errors, text
    assert result.program.rules == tuple(sorted(syntax.rules, key=lambda r: r.number))
    assert format_program(result.program) == text
    comments = [i.text for i in syntax.items if isinstance(i, Comment)]
    assert [i.text for i in result.syntax.items if isinstance(i, Comment)] == comments
    assert [r.comment for r in result.program.syntax.rules] == [r.comment for r in syntax.rules]
