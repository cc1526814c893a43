"""Reads the RULEBLOCK: operator settings and rules with their conditions.

    RULE 3 : IF front IS near AND NOT (left IS far) THEN v IS slow, phi IS right WITH 0.5;

Conditions follow IEC 61131-7: NOT binds tighter than AND, AND tighter than OR, and
parentheses group. `x IS NOT t` is the complement of `x IS t`.
"""

from __future__ import annotations

from collections.abc import Callable

from exmor.fuzzy import syntax as s
from exmor.fuzzy.cursor import ALGORITHMS, KEYWORDS, MAX_RULE_NUMBER, Cursor, Stop
from exmor.fuzzy.lexer import BAD, COLON, COMMA, LPAREN, NUMBER, RPAREN, SEMI, WORD
from exmor.fuzzy.problems import error
from exmor.language.diagnostics import show


def rule_block(cursor: Cursor) -> s.RuleBlock:
    """RULEBLOCK [name] … END_RULEBLOCK (the cursor stands on RULEBLOCK)."""
    start = cursor.advance()
    name = None
    if cursor.token.kind == WORD and cursor.token.keyword not in KEYWORDS:
        name = cursor.name("a name")
    items, end_line = cursor.statements("RULEBLOCK", start, lambda: _item(cursor))
    return s.RuleBlock(name, tuple(items), s.Span(*start.span), end_line)


def _item(cursor: Cursor) -> s.Operator | s.Rule:
    token = cursor.token
    keyword = token.keyword
    if keyword == "RULE":
        return _rule(cursor)
    if keyword in ALGORITHMS and cursor.peek().kind == COLON:
        cursor.advance()
        cursor.advance()
        algorithm = cursor.token
        allowed = ALGORITHMS[keyword]
        if algorithm.keyword not in allowed:
            if algorithm.kind == WORD:
                raise cursor.unsupported(algorithm, f"{keyword} : {algorithm.text}",
                                         f"use {keyword} : {' or '.join(allowed)}")
            raise cursor.fail(" or ".join(allowed))
        cursor.advance()
        cursor.expect(SEMI, "`;`")
        return s.Operator(keyword, algorithm.keyword, s.Span(*token.span))
    if token.kind == WORD and keyword not in KEYWORDS and cursor.peek().kind == COLON:
        raise cursor.unsupported(token, f"the setting {show(token.text)}",
                                 "a RULEBLOCK sets AND, OR, ACT and ACCU")
    raise cursor.fail("RULE, AND, OR, ACT, ACCU or END_RULEBLOCK")


def _rule(cursor: Cursor) -> s.Rule:
    start = cursor.advance()
    token = cursor.token
    if token.kind != NUMBER or not token.text.isdigit() or int(token.text) > MAX_RULE_NUMBER:
        raise cursor.fail(f"a rule number (a whole number from 0 to {MAX_RULE_NUMBER})")
    number_token = cursor.advance()
    number = int(number_token.text)
    cursor.expect(COLON, f"`:` after RULE {number}")
    cursor.expect_keyword("IF", "`IF`")
    condition = _or(cursor)
    if not cursor.at("THEN"):
        raise cursor.fail("AND, OR or THEN")
    cursor.advance()
    conclusions = [_conclusion(cursor)]
    while cursor.token.kind == COMMA:
        cursor.advance()
        conclusions.append(_conclusion(cursor))
    weight = None
    if cursor.at("WITH"):
        cursor.advance()
        weight = cursor.number("a weight (a number from 0 to 1)")
        if cursor.token.kind == COMMA:
            raise cursor.unsupported(cursor.token, "WITH before another conclusion",
                                     "one WITH at the end weights the whole rule")
    if cursor.token.kind != SEMI:
        raise cursor.fail("`,`, WITH or `;`" if weight is None else "`;`")
    end = cursor.advance()
    head_end = number_token.end_col if number_token.line == start.line else start.end_col
    return s.Rule(number, condition, tuple(conclusions), weight,
                  s.Span(start.line, start.col, head_end), end.line)


def _conclusion(cursor: Cursor) -> s.Conclusion:
    variable = cursor.name("an output such as `v` or `phi`")
    cursor.expect_keyword("IS", f"`IS` after {show(variable.text)}")
    term = cursor.name(f"a term of {show(variable.text)}")
    return s.Conclusion(variable, term)


MAX_NESTING = 30
"""NOT and parentheses nest at most this deep in one condition."""

MAX_TESTS = 100
"""A condition has at most this many `variable IS term` tests. Both limits lie far beyond
any rule a person writes; without them a generated file (NOT two hundred times, a
thousand tests in a row) ran the checker and the compiled rules out of Python's recursion
and nesting limits, a traceback instead of a message."""


def _or(cursor: Cursor) -> s.Condition:
    return _Condition(cursor).any_of()


class _Condition:
    """Reads one rule's condition, counting how deep it nests and how many tests it has."""

    def __init__(self, cursor: Cursor) -> None:
        self.cursor = cursor
        self.depth = 0
        self.tests = 0

    def any_of(self) -> s.Condition:
        return self._chain("OR", s.Or, self.all_of)

    def all_of(self) -> s.Condition:
        return self._chain("AND", s.And, self.unary)

    def _chain(self, word: str, node: type[s.And] | type[s.Or],
               operand: Callable[[], s.Condition]) -> s.Condition:
        """Operands joined by `word`, left to right."""
        left = operand()
        while self.cursor.at(word):
            self.cursor.advance()
            left = node(left, operand())
        return left

    def unary(self) -> s.Condition:
        cursor = self.cursor
        if cursor.at("NOT") or cursor.token.kind == LPAREN:
            if self.depth >= MAX_NESTING:
                raise cursor.unsupported(
                    cursor.token, f"a condition nested more than {MAX_NESTING} deep "
                    "(NOT and parentheses)", "NOT NOT cancels out; split the rest over "
                    "several rules")
            self.depth += 1
            try:
                if cursor.advance().kind != LPAREN:
                    return s.Not(self.unary())
                inner = self.any_of()
                cursor.expect(RPAREN, "AND, OR or `)`")
                return inner
            finally:
                self.depth -= 1
        if self.tests >= MAX_TESTS:
            raise cursor.unsupported(cursor.token, f"a condition of more than {MAX_TESTS} "
                                     "tests", "split it over several rules")
        self.tests += 1
        variable = cursor.name("a test such as `ir0 IS near`")
        if cursor.token.kind == BAD and cursor.token.text == "=":  # not "FCL assigns with :="
            cursor.problems.append(error(
                cursor.source, cursor.token.span, "expected",
                f"expected `IS` after {show(variable.text)}, found `=`",
                f"a test reads `{variable.text} IS` and a term"))
            raise Stop()
        cursor.expect_keyword("IS", f"`IS` after {show(variable.text)}")
        negated = cursor.at("NOT")
        if negated:
            cursor.advance()
        term = cursor.name(f"a term of {show(variable.text)}")
        return s.Is(variable, term, negated)
