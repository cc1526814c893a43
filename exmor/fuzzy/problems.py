"""The kinds of problem a fuzzy controller file can have, and one way to report each.

The diagnostics are the ones every language shares (`exmor.language.Diagnostic`): the same
one-line form `FILE:LINE:COL: error: message (hint)` and the same caret rendering, so
`exmor check` shows `.rules` and `.fcl` files alike. Each kind has a short name, listed in docs/fuzzy.md
with an example; the golden files in tests/fuzzy/invalid/ show every one.
"""

from __future__ import annotations

import difflib
from collections.abc import Collection

from exmor.language.diagnostics import ERROR, WARNING, Diagnostic
from exmor.language.text import keyboard_form

FCL_CODES: dict[str, str] = {
    # reading (lexer, parser)
    "bad-character": "a character that has no meaning in FCL",
    "bad-number": "a malformed number",
    "unclosed-comment": "a `(*` or `/*` comment without its `*)` or `*/`",
    "expected": "something else stands where a part of FCL belongs",
    "not-supported": "FCL (or near-FCL) outside the subset ExmoR reads",
    "missing-end": "a block without its END_… line",
    "trailing-text": "text after END_FUNCTION_BLOCK",
    # meaning (checker)
    "unknown-input": "an input that is neither a rule variable nor an aggregate",
    "no-such-sensor": "a sensor number outside 0..7, e.g. `ir9`",
    "not-an-output": "an output other than `v` or `phi`",
    "duplicate": "something declared or set twice",
    "undeclared": "a variable used without being declared",
    "missing-block": "a declared variable without its FUZZIFY or DEFUZZIFY block, or no rules",
    "unknown-term": "a term its variable does not have",
    "wrong-direction": "an output tested in a condition, or an input in a conclusion",
    "set-twice": "one rule concluding the same output twice",
    "bad-aggregate": "an aggregate that is undeclared or mixes kinds of values",
    "goal-variable": "rho, alpha or beta in a level without a goal",
    "not-available": "a variable the level does not offer",
    "operator-pair": "AND and OR that are not one of IEC 61131-7's pairs",
    "bad-method": "a METHOD that does not fit the kind of terms",
    "unused": "an input no rule tests, or an output no rule sets (warning)",
    # numbers (binding the named values)
    "unknown-name": "a word that is not a named value of the variable's kind",
    "category-mismatch": "a named value of another kind, e.g. a speed for a distance",
    "bad-points": "points whose x do not increase, or a degree outside 0..1",
    "bad-shape": "a TRIAN, TRAPE, GAUSS, GBELL or SIGM with the wrong count or order of "
                 "numbers",
    "bad-range": "an empty RANGE, or a point or DEFAULT outside the RANGE",
    "bad-weight": "a WITH weight outside 0..1",
    "name-gone": "a named value the controller uses is missing from new named values",
    # files
    "not-utf8": "a file that is not UTF-8 text",
    "unreadable": "a file that cannot be read",
}
"""Every kind of fuzzy-controller diagnostic, by its short name."""


def error(source: str, span: tuple[int, int, int], code: str, message: str,
          hint: str | None = None) -> Diagnostic:
    """An error at `span` = (line, col, end_col)."""
    assert code in FCL_CODES, code
    line, col, end_col = span
    return Diagnostic(source, line, col, end_col, ERROR, message, hint, code)


def warning(source: str, span: tuple[int, int, int], code: str, message: str,
            hint: str | None = None) -> Diagnostic:
    """A warning at `span`: the controller still runs."""
    assert code in FCL_CODES, code
    line, col, end_col = span
    return Diagnostic(source, line, col, end_col, WARNING, message, hint, code)


def suggest(word: str, choices: Collection[str]) -> str | None:
    """"did you mean `x`?" for the closest choice (ties go to one with the same first
    letter: `iro` is `ir0`, not `rho`), or None when nothing is close."""
    meant = keyboard_form(word)
    if meant in choices:
        return f"did you mean `{meant}`?"
    scored = [(difflib.SequenceMatcher(None, word, c).ratio(), c[:1] == word[:1], c)
              for c in sorted(choices)]
    close = [entry for entry in scored if entry[0] >= 0.6]
    if not close:
        return None
    best = max(close, key=lambda entry: (entry[0], entry[1]))
    return f"did you mean `{best[2]}`?"


def a(noun: str) -> str:
    """`noun` with its indefinite article: a sensor distance, an angle."""
    return f"{'an' if noun[:1] in 'aeiou' else 'a'} {noun}"
