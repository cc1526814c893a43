"""Writes rules back as canonical text: the paper's layout, comments kept.

Canonical means: `N: test, test; outcome; outcome`, no spaces around operators, one space
after `,` and `;`, `v` before `phi`, numbers in their shortest exact form, two spaces before
a trailing comment, at most one blank line in a row and none at the ends. Formatting
formatted text changes nothing, and the formatted text parses to an equal program.
"""

from __future__ import annotations

from exmor.language.syntax import NameRef, Value
from exmor.language.text import format_number
from exmor.language.vocabulary import OUTPUTS
from exmor.rules.program import Program
from exmor.rules.syntax import Act, Blank, Comment, Jump, Outcome, Rule, RulesFile, Test


def canonical_number_text(text: str) -> str:
    """`007` → `7`, `1.50` → `1.5`, `-0.0` → `0`: the same number, never longer."""
    negative = text.startswith("-")
    whole, _, fraction = (text[1:] if negative else text).partition(".")
    digits = (whole.lstrip("0") or "0") + ("." + fraction.rstrip("0") if fraction.rstrip("0")
                                          else "")
    return "0" if digits == "0" else ("-" if negative else "") + digits


def format_value(value: Value) -> str:
    if isinstance(value, NameRef):
        return value.word
    if value.text:  # as written, tidied: keeps every number within the lexer's limits
        return canonical_number_text(value.text)
    return format_number(value.value)


def format_test(test: Test) -> str:
    return f"{test.variable}{test.op}{format_value(test.value)}"


def format_outcome(outcome: Outcome) -> str:
    if isinstance(outcome, Jump):
        return f"#{outcome.target}"
    assert isinstance(outcome, Act)
    order = {name: i for i, name in enumerate(OUTPUTS)}
    ordered = sorted(outcome.assignments, key=lambda a: order.get(a.output, len(order)))
    return ", ".join(f"{a.output}={format_value(a.value)}" for a in ordered)


def format_rule(rule: Rule) -> str:
    """One rule as a line, with its trailing comment if it has one."""
    parts = [f"{rule.number}: " + ", ".join(format_test(t) for t in rule.tests)]
    parts += [format_outcome(o) for o in rule.outcomes()]
    line = "; ".join(parts)
    if rule.comment is not None:
        line += f"  //{rule.comment}"
    return line


def format_rules(syntax: RulesFile) -> str:
    """The whole file in canonical form (ends with one newline)."""
    lines: list[str] = []
    for item in syntax.items:
        if isinstance(item, Blank):
            if lines and lines[-1] != "":
                lines.append("")
        elif isinstance(item, Comment):
            lines.append(f"//{item.text}")
        else:
            lines.append(format_rule(item))
    while lines and lines[-1] == "":
        lines.pop()
    return "\n".join(lines) + "\n"


def format_program(program: Program) -> str:
    """The program's file in canonical form, with its comments."""
    return format_rules(program.syntax)
