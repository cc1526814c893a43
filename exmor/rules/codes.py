"""The kinds of problem a rule file can have, by their short names.

Every diagnostic of the rule language (and of the named values and files it reads) carries
one of these codes; docs/rules.md lists each with an example, and the golden files in
tests/rules/ show every one. The fuzzy language keeps its own list (exmor.fuzzy.problems).
"""

from __future__ import annotations

CODES: dict[str, str] = {
    # syntax (parser, lexer)
    "bad-character": "a character that has no meaning in a rule",
    "bad-number": "a malformed number, or a number with a unit",
    "bad-comment": "a single `/` (comments start with `//`)",
    "missing-number": "a line that does not start with a rule number",
    "bad-rule-number": "a rule number that is not a whole number from 0 to 999999999",
    "missing-colon": "no `:` after the rule number",
    "missing-condition": "no test before the first `;`",
    "bad-test": "a test that is not VARIABLE OP VALUE",
    "missing-operator": "a test without a comparison operator",
    "unknown-operator": "an operator such as `=>` or `==`",
    "missing-value": "no number or named value after an operator",
    "missing-semicolon": "no `;` after the condition",
    "no-outcome": "a rule with a condition but no outcome",
    "missing-outcome": "nothing after a `;`",
    "bad-outcome": "an outcome that is neither assignments nor a jump",
    "test-in-outcome": "a comparison where an outcome belongs",
    "trailing-junk": "text after the end of a rule",
    "too-many-parts": "more than two outcomes",
    # meaning (checker)
    "no-rules": "a file without any rule",
    "duplicate-rule": "two rules with the same number",
    "no-such-sensor": "a sensor number outside 0..7, e.g. `ir9`",
    "unknown-variable": "a word that is not a variable where a variable belongs",
    "value-first": "a named value or number on the left of a test",
    "variable-as-value": "a variable where a number or named value belongs",
    "unknown-name": "a word that is not a named value",
    "category-mismatch": "a named value of the wrong kind, e.g. a speed for a distance",
    "not-an-output": "an assignment to something other than `v` or `phi`",
    "set-twice": "`v` or `phi` set twice in one outcome",
    "goal-variable": "rho, alpha or beta in a level without a goal",
    "not-available": "a variable the level does not offer",
    "missing-rule": "a jump to a rule that does not exist",
    "jump-back": "a jump to an earlier rule or to the same rule",
    "unreachable": "a rule that no path reaches (warning)",
    "never-holds": "a test that can never hold where it stands (warning)",
    "beyond-limit": "an outcome faster than the wheels drive (warning)",
    "split-command": "`v` in the third part and `phi` in the fourth: one command split by `;` (warning)",
    "name-contradiction": "named values that contradict their words, e.g. near > close (warning)",
    "unknown-level": "a `// level:` header naming a level that does not exist (warning)",
    "name-gone": "a named value the program uses is missing from new named values",
    # files
    "not-utf8": "a file that is not UTF-8 text",
    "unreadable": "a file that cannot be read",
    "names-file": "a problem in an options file of named values",
}
"""Every kind of diagnostic, by its short name; the docs list them all with an example."""
