"""No text can crash the checker: any input gives a program or diagnostics, never an
exception, and every diagnostic points inside the file."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from exmor.language import render_all
from exmor.language.text import split_lines
from exmor.rules import compile_rules, format_program

_PIECES = ["0", "1", "12", "-5", "2.5", ".5", "1.", "99999999999", "1e3", "50mm", ":", ";",
           ",", "#", "=", "<", ">", "<=", ">=", "!=", "=>", "==", "!", "≤", "ir0", "ir9",
           "ir7", "amb2", "raw3", "rho", "alpha", "beta", "v", "phi", "far", "near", "close",
           "fast", "slow", "r_fast", "l_slow", "pos_small", "x", "ü", "//", "/", " ", "\t",
           "\n", "\r\n", "\u00a0", "\x00", "\x1b[31m", "\ufeff", "\u2028", "é", "𝔵"]

token_soup = st.lists(st.sampled_from(_PIECES), max_size=60).map("".join)


_VALUES = {"ir0": ["far", "close", "50"], "ir3": ["near", "touching", "12.5"],
           "rho": ["near", "far", "200"], "alpha": ["pos_small", "neg_big", "-5"],
           "v": ["fast", "slow", "0"], "phi": ["r_fast", "l_slow", "-30"]}


# Strategies are built once: one made inside a draw is validated afresh on every draw.
_VALUE = {variable: st.sampled_from(words) for variable, words in _VALUES.items()}
_VARIABLE = st.sampled_from(sorted(_VALUES))
_OP = st.sampled_from(["<", ">", "<=", ">=", "=", "!="])
_OUTPUTS = st.sampled_from([["v"], ["phi"], ["v", "phi"]])
_PIECE = st.sampled_from(_PIECES)
_DAMAGES = st.sampled_from([0, 0, 1, 2])
_DAMAGE = st.sampled_from(["delete", "insert", "repeat"])
_SPACING = st.sampled_from([" ", ""])


@st.composite
def _rule_tokens(draw, number: int) -> list[str]:
    """A well-formed rule numbered `number`, its jumps mostly forward."""
    def outcome() -> list[str]:
        if draw(st.booleans()):
            return ["#", str(number + draw(st.integers(-1, 3)))]
        tokens: list[str] = []
        for i, output in enumerate(draw(_OUTPUTS)):
            tokens += ([","] if i else []) + [output, "=", draw(_VALUE[output])]
        return tokens

    tokens = [str(number), ":"]
    for i in range(draw(st.integers(1, 3))):
        variable = draw(_VARIABLE)
        tokens += ([","] if i else []) + [variable, draw(_OP), draw(_VALUE[variable])]
    tokens += [";"] + outcome()
    if draw(st.booleans()):
        tokens += [";"] + outcome()
    return tokens


@st.composite
def near_miss_files(draw) -> str:
    """A few rules, some of them damaged by deleting, repeating or inserting a token."""
    lines = []
    for number in range(draw(st.integers(1, 6))):
        tokens = draw(_rule_tokens(number))
        for _ in range(draw(_DAMAGES)):
            where = draw(st.integers(0, len(tokens)))
            action = draw(_DAMAGE)
            if action == "delete" and where < len(tokens):
                del tokens[where]
            elif action == "insert":
                tokens.insert(where, draw(_PIECE))
            elif where < len(tokens):
                tokens.insert(where, tokens[where])
        lines.append(draw(_SPACING).join(tokens))
    return "\n".join(lines)


any_text = st.text(max_size=400)
long_lines = st.builds(lambda piece, n: piece * n, st.sampled_from(_PIECES), st.integers(0, 3000))


def _assert_sane(text: str) -> None:
    result = compile_rules(text, "fuzz.rules")
    lines = split_lines(text)
    for d in result.diagnostics:
        assert 1 <= d.line <= max(1, len(lines)), d
        assert d.col >= 1 and d.end_col > d.col, d
        assert d.severity in ("error", "warning") and d.message and d.code
        assert "\n" not in d.render()
    if result.program is None:
        assert any(d.is_error for d in result.diagnostics)
    else:
        assert not any(d.is_error for d in result.diagnostics)
        again = compile_rules(format_program(result.program), "fuzz.rules")
        assert again.program == result.program
    render_all(result.diagnostics, terminal=True, sources={"fuzz.rules": lines})


@settings(max_examples=400, suppress_health_check=[HealthCheck.too_slow])
@given(any_text)
def test_arbitrary_unicode_text_gives_a_program_or_diagnostics(text):
    _assert_sane(text)


@settings(max_examples=600, suppress_health_check=[HealthCheck.too_slow])
@given(token_soup)
def test_near_miss_rule_text_gives_a_program_or_diagnostics(text):
    _assert_sane(text)


@settings(max_examples=600, suppress_health_check=[HealthCheck.too_slow])
@given(near_miss_files())
def test_damaged_rule_files_give_a_program_or_diagnostics(text):
    _assert_sane(text)


@settings(max_examples=60, suppress_health_check=[HealthCheck.too_slow])
@given(long_lines)
def test_very_long_lines_give_a_program_or_diagnostics(text):
    _assert_sane(text)


@settings(max_examples=200)
@given(st.binary(max_size=300))
def test_arbitrary_bytes_in_a_file_give_a_program_or_diagnostics(tmp_path_factory, data):
    from exmor.rules import load_rules

    path = tmp_path_factory.mktemp("fuzz") / "f.rules"
    path.write_bytes(data)
    result = load_rules(path)
    assert result.program is not None or result.errors


def test_a_sensor_with_thousands_of_digits_is_just_no_such_sensor():
    (d,) = compile_rules("0: ir" + "9" * 5000 + "<far; v=0", "f.rules").diagnostics
    assert d.code == "no-such-sensor"


def test_a_thousand_bad_lines_are_all_reported():
    result = compile_rules("0: ir0<far; v=0\n" + "x\n" * 1000, "f.rules")
    assert len(result.errors) == 1000
