"""How a diagnostic looks: one line when piped, the source line and a caret on a terminal."""

from __future__ import annotations

from exmor.language import ERROR, WARNING, Diagnostic, render_all, render_for_terminal
from exmor.language.diagnostics import show
from exmor.fuzzy import compile_fcl
from exmor.rules import compile_rules
from tests.fuzzy.golden import VALID as FCL_VALID


def test_one_line_form_with_and_without_hint():
    d = Diagnostic("a.rules", 3, 7, 9, ERROR, "unknown operator `=>`", "did you mean `>=`?")
    assert d.render() == "a.rules:3:7: error: unknown operator `=>` (did you mean `>=`?)"
    w = Diagnostic("a.rules", 4, 1, 2, WARNING, "no path reaches rule 5")
    assert str(w) == "a.rules:4:1: warning: no path reaches rule 5"


def test_terminal_form_puts_a_caret_and_tildes_under_the_span():
    d = Diagnostic("a.rules", 1, 8, 12, ERROR, "unknown named value `fsat`")
    text = render_for_terminal(d, ["0: ir0<fsat; v=0"], colour=False)
    assert text.splitlines() == ["a.rules:1:8: error: unknown named value `fsat`",
                                 "    1 | 0: ir0<fsat; v=0",
                                 "      |        ^~~~"]


def test_the_caret_lines_up_under_tabs():
    (d,) = compile_rules("0:\t\tir9<far; v=0", "t.rules").diagnostics
    lines = render_for_terminal(d, ["0:\t\tir9<far; v=0"], colour=False).splitlines()
    assert lines[2] == "      |   \t\t^~~"


def test_a_caret_at_the_end_of_the_line_points_just_after_it():
    (d,) = compile_rules("0: ir0<far", "t.rules").diagnostics
    lines = render_for_terminal(d, ["0: ir0<far"], colour=False).splitlines()
    assert lines[1:] == ["    1 | 0: ir0<far", "      |           ^"]


def test_control_characters_are_not_sent_to_the_terminal():
    text = "0: ir0<far; v=0 \x1b[2J"
    (d,) = compile_rules(text, "t.rules").diagnostics
    assert d.message == "unexpected character `U+001B`"
    shown = render_for_terminal(d, [text], colour=False)
    assert "\x1b" not in shown and "\N{REPLACEMENT CHARACTER}" in shown


def test_long_lines_are_cut_around_the_problem():
    line = "0: ir0<far" + ", ir0<far" * 200 + ", ir9<far" + ", ir0<far" * 200 + "; v=0"
    (d,) = compile_rules(line, "t.rules").diagnostics
    source, marker = render_for_terminal(d, [line], colour=False).splitlines()[1:]
    assert len(source) < 130 and source.count("…") == 2
    assert source[marker.index("^"):].startswith("ir9")


def test_show_quotes_user_text_safely():
    assert show("ir0") == "`ir0`"
    assert show("a\u00a0b") == "`aU+00A0b`"
    assert show("x" * 100).endswith("…`") and len(show("x" * 100)) == 42
    # an accent typed alone has nothing to sit on: it showed as an empty-looking quote
    assert show("\u0301") == "`U+0301`" and show("e\u0301") == "`e\u0301`"


def test_a_name_typed_in_another_scripts_digits_or_full_width_is_read_as_meant():
    # `ir٣` (an Arabic-Indic 3, as a keyboard layout types it) was "did you mean `ir7` or
    # `ir6` or `ir5`?"; full-width letters come from an input method
    for written, meant in (("ir\u0663", "ir3"), ("\uff49\uff52" + "0", "ir0")):
        (d,) = compile_rules(f"0: {written}<far; v=0\n", "t.rules").diagnostics
        assert d.hint == f"did you mean `{meant}`?", d.render()
    fcl = compile_fcl((FCL_VALID / "minimal.fcl").read_text(encoding="utf-8").replace(
        "if ir2 is", "if ir\u0662 is"), "m.fcl")
    assert [d.render() for d in fcl.diagnostics] == [  # FCL names are ASCII
        "m.fcl:7:28: error: unexpected character `\u0662` (write the plain `2`)"]


def test_render_all_plain_is_one_line_per_diagnostic():
    result = compile_rules("0: ir9<far; #0\n", "t.rules")
    assert render_all(result.diagnostics).splitlines() == [
        "t.rules:1:4: error: there is no sensor `ir9` (sensors are `ir0`..`ir7`)",
        "t.rules:1:13: error: rule 0 jumps to itself (a decision tree cannot loop: jump to a "
        "higher rule number)"]
