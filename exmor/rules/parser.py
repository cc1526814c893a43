"""Turns the text of a rule file into a syntax tree, reporting every line's problem at once.

The grammar, one rule per line (blank lines and `//` comments allowed anywhere):

    rule      = NUMBER ":" condition ";" outcome [ ";" outcome ]
    condition = test { "," test }
    test      = WORD OPERATOR value          OPERATOR: <  >  <=  >=  =  !=
    outcome   = "#" NUMBER | assignment { "," assignment }
    assignment= WORD "=" value
    value     = NUMBER | WORD

A line with a syntax error is reported and skipped, then parsing goes on with the next line
(each line is a rule of its own, so that is where the parser resynchronises). A mistyped
operator such as `=>` is reported and read as the operator it was meant to be, so that the
rest of its line is still checked. Meaning (which words are variables or named values,
where jumps go) is the checker's job.
"""

from __future__ import annotations

from typing import NoReturn

from exmor.language.diagnostics import ERROR, Diagnostic, show
from exmor.language.syntax import NameRef, Number, Span, Value
from exmor.language.text import decimal_comma_hint, split_lines
from exmor.rules.lexer import (AND_HINT, BAD, COLON, COMMA, END, HASH, IDENT, NUMBER, OP,
                               OR_HINT, SEMI, LexedLine, Token, lex_line)
from exmor.rules.syntax import (Act, Assignment, Blank, Comment, Jump, Outcome, Rule,
                                RulesFile, Test)

OPERATORS: tuple[str, ...] = ("<", ">", "<=", ">=", "=", "!=")

OPERATOR_FIXES: dict[str, str] = {
    "=>": ">=", "=<": "<=", "==": "=", "<>": "!=", "!": "!=", "=!": "!=",
    "≤": "<=", "≥": ">=", "≠": "!=",
}
"""Operators people type by habit (or from other languages) and what they meant."""

FLIPPED: dict[str, str] = {"<": ">", ">": "<", "<=": ">=", ">=": "<=", "=": "=", "!=": "!="}
"""`a < b` is `b > a`: used to suggest writing the variable first."""

MAX_RULE_NUMBER_DIGITS = 9
_OPERATOR_LIST = "the operators are <, >, <=, >=, = and !="
_RULE_EXAMPLE = "a rule looks like `0: ir0<close; v=0, phi=r_slow`"
_CONNECTIVES = {
    "and": AND_HINT, "or": OR_HINT,
    "then": "the condition ends with `;`, then comes what to do: `ir0<close; v=0, phi=r_fast`",
}
"""Words from other languages between tests, and how a rule says them."""
_JUMP_WORDS = {word: "a jump to a rule is written `#2`" for word in ("goto", "jump", "go")}
"""Words for a jump, where an outcome is expected."""


class _LineError(Exception):
    """Raised inside a line once its syntax error is reported: skip the rest of the line."""


def parse(text: str, source: str = "<rules>") -> tuple[RulesFile, list[Diagnostic]]:
    """The syntax tree of `text` and the syntax errors of all its lines."""
    lines = split_lines(text)
    items: list[Rule | Comment | Blank] = []
    diagnostics: list[Diagnostic] = []
    broken: set[int] = set()
    broken_lines = 0
    for number, line in enumerate(lines, start=1):
        lexed = lex_line(line)
        if not lexed.tokens:
            if lexed.comment is None:
                items.append(Blank(number))
            else:
                items.append(Comment(lexed.comment.rstrip(), number))
            continue
        parser = _LineParser(source, number, lexed)
        rule = parser.parse_rule()
        diagnostics.extend(parser.diagnostics)
        if rule is not None:
            items.append(rule)
        else:
            broken_lines += 1
            if parser.rule_number is not None:
                broken.add(parser.rule_number)
    syntax = RulesFile(source, tuple(items), frozenset(broken), len(lines), broken_lines)
    return syntax, diagnostics


def _joined(first: Outcome, second: Outcome) -> str | None:
    """`v=0, phi=r_slow` when two outcomes set different outputs (one command split by a
    `;` that should be a `,`), else None."""
    if not (isinstance(first, Act) and isinstance(second, Act)):
        return None
    outputs = [a.output for a in first.assignments + second.assignments]
    if len(set(outputs)) != len(outputs):
        return None
    return ", ".join(f"{a.output}={_value_text(a.value)}"
                     for a in first.assignments + second.assignments)


def _value_text(value: Value) -> str:
    return value.text if isinstance(value, Number) else value.word


def _describe(token: Token) -> str:
    if token.kind == END:
        return "the end of the line"
    if token.kind in (IDENT, NUMBER, OP):
        return show(token.text)
    return token.kind


class _LineParser:
    """Parses one lexed line; stops at the first error that leaves nothing to go on."""

    def __init__(self, source: str, line: int, lexed: LexedLine) -> None:
        self.source = source
        self.line = line
        self.tokens = lexed.tokens
        self.comment = lexed.comment.rstrip() if lexed.comment is not None else None
        self.pos = 0
        self.diagnostics: list[Diagnostic] = []
        self.rule_number: int | None = None
        end_col = self.tokens[-1].end_col if self.tokens else 1
        self.end = Token(END, "", end_col, end_col + 1)

    # -- helpers -------------------------------------------------------------------------

    def peek(self, ahead: int = 0) -> Token:
        index = self.pos + ahead
        return self.tokens[index] if index < len(self.tokens) else self.end

    def take(self) -> Token:
        token = self.peek()
        self.pos += 1
        return token

    def span(self, first: Token, last: Token | None = None) -> Span:
        return Span(self.line, first.col, (last or first).end_col)

    def report(self, token: Token, code: str, message: str, hint: str | None = None) -> None:
        self.diagnostics.append(Diagnostic(self.source, self.line, token.col, token.end_col,
                                           ERROR, message, hint, code))

    def fail(self, token: Token, code: str, message: str, hint: str | None = None) -> NoReturn:
        if token.kind == BAD:  # the lexer's reason is the more precise one
            self.report(token, token.code, token.problem, token.hint)
        else:
            self.report(token, code, message, hint)
        raise _LineError

    # -- grammar -------------------------------------------------------------------------

    def parse_rule(self) -> Rule | None:
        try:
            return self._rule()
        except _LineError:
            return None

    def _rule(self) -> Rule:
        first = self.peek()
        if first.kind == COLON:
            self.fail(first, "missing-number", "this rule has no number before `:`",
                      "a rule starts with its number, like `0:`")
        if first.kind != NUMBER:
            self.fail(first, "missing-number", "expected a rule number at the start of the line",
                      f"{_RULE_EXAMPLE}; a comment starts with `//`")
        number = self.whole_number(self.take())
        self.rule_number = number
        colon = self.peek()
        if colon.kind != COLON:
            self.fail(colon, "missing-colon", f"expected `:` after the rule number {number}")
        self.take()
        tests = self.condition(number)
        then = self.outcome()
        otherwise: Outcome | None = None
        after = self.peek()
        if after.kind == SEMI:
            separator = self.take()
            otherwise = self.outcome()
            after = self.peek()
            if after.kind == SEMI:
                joined = _joined(then, otherwise)
                if joined is not None:  # `v=0; phi=r_slow; …`: one command, split
                    self.fail(separator, "too-many-parts", "a rule has at most two outcomes",
                              f"join outputs with `,`, not `;`: `{joined}`")
                self.fail(after, "too-many-parts", "a rule has at most two outcomes",
                          "the third part is done when the condition holds, "
                          "the fourth when it does not")
            if after.kind != END:
                self.fail(after, "trailing-junk",
                          f"unexpected {_describe(after)} after the end of the rule")
        elif after.kind != END:
            self.fail(after, "trailing-junk",
                      f"unexpected {_describe(after)} after the outcome",
                      "join assignments with `,` and separate the outcomes with `;`")
        last = self.tokens[-1]
        return Rule(number, tuple(tests), then, otherwise, self.comment,
                    self.span(first), self.span(first, last))

    def decimal_comma(self, token: Token) -> str | None:
        """The hint for a number written with a decimal comma (`ir2<5,5`, `v=2,5`): a
        number, a comma and `token`, a number, with no space between them."""
        if token.kind != NUMBER or self.pos < 2:
            return None
        comma, before = self.tokens[self.pos - 1], self.tokens[self.pos - 2]
        if comma.kind == COMMA and before.kind == NUMBER \
                and before.end_col == comma.col and comma.end_col == token.col:
            return decimal_comma_hint(before.text, token.text)
        return None

    def whole_number(self, token: Token) -> int:
        text = token.text
        if not text.isdigit() or len(text) > MAX_RULE_NUMBER_DIGITS:
            self.fail(token, "bad-rule-number", f"{show(text)} is not a rule number",
                      "rule numbers are whole numbers from 0 to 999999999")
        return int(text)

    def condition(self, number: int) -> list[Test]:
        start = self.peek()
        if start.kind in (SEMI, END):
            self.fail(start, "missing-condition", f"rule {number} has no condition",
                      "write a test such as `ir0<close` before the `;`")
        tests = [self.test()]
        while True:
            token = self.peek()
            if token.kind == COMMA:
                self.take()
                if self.peek().kind in (SEMI, END):
                    self.fail(self.peek(), "bad-test", "expected another test after `,`")
                tests.append(self.test())
            elif token.kind == SEMI:
                self.take()
                return tests
            elif token.kind == END:
                self.fail(token, "no-outcome", f"rule {number} has no outcome",
                          "after the condition write `;` and what to do, "
                          "like `; v=0, phi=r_slow` or `; #2`")
            else:
                word = token.text.lower() if token.kind == IDENT else ""
                self.fail(token, "missing-semicolon", "expected `;` after the condition",
                          _CONNECTIVES.get(word, "tests are joined with `,`; the condition "
                                                 "ends with `;`, then comes what to do"))

    def test(self) -> Test:
        token = self.peek()
        if token.kind == IDENT:
            self.take()
            op, op_token = self.operator(token)
            value = self.value(op_token)
            return Test(token.text, op, value, self.span(token), self.span(op_token))
        if (token.kind == NUMBER and self.peek(1).kind == OP and self.peek(2).kind == IDENT
                and self.peek(1).text in FLIPPED):
            op, word = self.peek(1).text, self.peek(2).text
            self.fail(token, "value-first", "a test starts with the variable",
                      f"write `{word}{FLIPPED[op]}{token.text}`")
        self.fail(token, "bad-test", f"expected a test such as `ir0<close`, "
                  f"found {_describe(token)}", self.decimal_comma(token))

    def operator(self, variable: Token) -> tuple[str, Token]:
        token = self.peek()
        if token.kind != OP:
            self.fail(token, "missing-operator",
                      f"expected an operator after {show(variable.text)}", _OPERATOR_LIST)
        self.take()
        if token.text in OPERATORS:
            return token.text, token
        fix = OPERATOR_FIXES.get(token.text)
        if fix is None:
            self.fail(token, "unknown-operator", f"unknown operator {show(token.text)}",
                      _OPERATOR_LIST)
        self.report(token, "unknown-operator", f"unknown operator {show(token.text)}",
                    f"did you mean `{fix}`?")
        return fix, token  # read on as if it were written right

    def value(self, after: Token) -> Value:
        token = self.peek()
        if token.kind == NUMBER:
            self.take()
            return Number(token.value, token.text, self.span(token))
        if token.kind == IDENT:
            self.take()
            return NameRef(token.text, self.span(token))
        self.fail(token, "missing-value",
                  f"expected a number or a named value after {show(after.text)}")

    def outcome(self) -> Outcome:
        token = self.peek()
        if token.kind == HASH:
            self.take()
            target = self.peek()
            if target.kind != NUMBER:
                self.fail(target, "bad-outcome", "expected a rule number after `#`",
                          "a jump is written like `#2`")
            number = self.whole_number(self.take())
            return Jump(number, self.span(token, target))
        if token.kind == IDENT:
            return self.assignments()
        if token.kind in (SEMI, END):
            self.fail(token, "missing-outcome", "expected an outcome after `;`",
                      "an outcome sets `v=…, phi=…` or jumps, like `#2`")
        hint = None
        if token.kind == NUMBER and token.text.isdigit():
            hint = f"did you mean `#{token.text}`?"
        self.fail(token, "bad-outcome", f"expected an outcome, found {_describe(token)}",
                  hint or "an outcome sets `v=…, phi=…` or jumps, like `#2`")

    def assignments(self) -> Act:
        first = self.peek()
        found: list[Assignment] = []
        while True:
            name = self.peek()
            if name.kind != IDENT:
                self.fail(name, "bad-outcome", "expected an assignment such as `phi=0` after `,`",
                          self.decimal_comma(name) or "separate the two outcomes with `;`")
            self.take()
            op = self.peek()
            if op.kind == OP and op.text == "=":
                self.take()
            elif op.kind == OP and op.text in OPERATORS:
                self.fail(op, "test-in-outcome",
                          f"`{name.text}{op.text}…` is a test, but here an outcome belongs",
                          "join tests with `,` before the first `;`; "
                          "an outcome sets values, like `v=slow, phi=0`")
            elif op.kind == OP and op.text == "==":
                self.take()
                self.report(op, "unknown-operator", "unknown operator `==`",
                            "set a value with `=`")
            else:
                self.fail(op, "bad-outcome", f"expected `=` after {show(name.text)}",
                          _JUMP_WORDS.get(name.text.lower(),
                                          "an outcome sets values, like `v=slow, phi=0`"))
            value = self.value(op)
            found.append(Assignment(name.text, value, self.span(name)))
            if self.peek().kind != COMMA:
                last = self.tokens[self.pos - 1]
                return Act(tuple(found), self.span(first, last))
            self.take()
