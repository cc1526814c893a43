"""What the editor colours in FCL: keywords, numbers, variables, named values, comments,
a block comment carried over lines."""

from __future__ import annotations

from exmor.fuzzy.highlight import highlight_line
from exmor.language_registry import FUZZY, RULES, language_of


def _parts(line: str, painted) -> dict[str, str]:
    return {line[start:end]: style for start, end, style in painted}


def test_a_line_of_fcl_is_coloured_by_what_the_reader_sees_in_it():
    line = "    TERM near := (0, 1) (close, 0);  // ir2 near"
    painted, state = highlight_line(line, {"close"})
    parts = _parts(line, painted)
    assert parts["TERM"] == "keyword" and parts["0"] == "number"
    assert parts["close"] == "name" and parts["// ir2 near"] == "comment"
    assert "near" not in parts  # a term of the file, not a named value
    assert state is None


def test_a_block_comment_colours_every_line_up_to_its_end():
    first, state = highlight_line("FUZZIFY ir0 (* what the", set())
    assert _parts("FUZZIFY ir0 (* what the", first) == {
        "FUZZIFY": "keyword", "ir0": "variable", "(* what the": "comment"}
    middle, state = highlight_line("left sensor sees", set(), state)
    assert middle == [(0, 16, "comment")] and state == "*)"
    last, state = highlight_line("in mm *) RANGE := (0 .. 60);", set(), state)
    assert _parts("in mm *) RANGE := (0 .. 60);", last) == {
        "in mm *)": "comment", "RANGE": "keyword", "0": "number", "60": "number"}
    assert state is None


def test_the_registry_gives_each_file_its_languages_colours():
    assert language_of("x.fcl").highlight is FUZZY.highlight
    painted, _ = language_of("x.rules").highlight("0: ir0<close; v=0", {"close"}, None)
    assert _parts("0: ir0<close; v=0", painted)["ir0"] == "variable"
    assert RULES.highlight is not FUZZY.highlight
