"""The parser's cursor over the tokens: the grammar's words, and reading or failing.

Shared by the block reader (parser.py) and the rule reader (rule_parser.py). Every helper
that cannot read what it expects records one diagnostic and raises `Stop`; the statement
loop then skips to the next statement, so each statement gives at most one error.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from exmor.fuzzy import syntax as s
from exmor.fuzzy.lexer import ASSIGN, BAD, COLON, EOF, NUMBER, SEMI, WORD, Token
from exmor.fuzzy.problems import error
from exmor.language.diagnostics import Diagnostic, show

KEYWORDS = frozenset("""
    FUNCTION_BLOCK END_FUNCTION_BLOCK VAR_INPUT VAR_OUTPUT END_VAR REAL AGGREGATE
    END_AGGREGATE FUZZIFY END_FUZZIFY DEFUZZIFY END_DEFUZZIFY RULEBLOCK END_RULEBLOCK TERM
    RANGE METHOD DEFAULT NC RULE IF THEN IS NOT AND OR WITH ACT ACCU MIN MAX PROD ASUM BSUM
    COG COGS COA LM RM TRIAN TRAPE GAUSS GBELL SIGM""".split())
"""Reserved words, in any case: none of them can name a variable, a term or a value."""

BLOCKS = ("VAR_INPUT", "VAR_OUTPUT", "AGGREGATE", "FUZZIFY", "DEFUZZIFY", "RULEBLOCK")
BLOCK_STARTS = frozenset(BLOCKS) | {"END_FUNCTION_BLOCK", "FUNCTION_BLOCK"}
METHODS = ("COG", "COGS", "COA", "LM", "RM")
ALGORITHMS = {"AND": ("MIN", "PROD"), "OR": ("MAX", "ASUM"), "ACT": ("MIN", "PROD"),
              "ACCU": ("MAX", "BSUM")}
MAX_RULE_NUMBER = 999_999_999

# The words that start a statement in each block; skipping after an error stops there.
_STATEMENTS = {
    "VAR_INPUT": frozenset(), "VAR_OUTPUT": frozenset(), "AGGREGATE": frozenset(),
    "FUZZIFY": frozenset({"TERM", "RANGE", "METHOD", "DEFAULT", "ACCU"}),
    "DEFUZZIFY": frozenset({"TERM", "RANGE", "METHOD", "DEFAULT", "ACCU"}),
    "RULEBLOCK": frozenset({"RULE", "AND", "OR", "ACT", "ACCU"}),
}
ENDS = {"VAR_INPUT": "END_VAR", "VAR_OUTPUT": "END_VAR", "AGGREGATE": "END_AGGREGATE",
        "FUZZIFY": "END_FUZZIFY", "DEFUZZIFY": "END_DEFUZZIFY", "RULEBLOCK": "END_RULEBLOCK"}


class Stop(Exception):
    """A statement cannot be read on; its error has been recorded."""


def describe(token: Token) -> str:
    """A token as a message names it: `near`, `;`, the end of the file."""
    if token.kind == EOF:
        return "the end of the file"
    if token.kind == WORD and token.keyword in KEYWORDS:
        return f"the keyword {show(token.text)}"
    return show(token.text)


class Cursor:
    """A position in the tokens of one file, and the diagnostics found so far."""

    def __init__(self, tokens: tuple[Token, ...], source: str) -> None:
        self.tokens = tokens
        self.pos = 0
        self.source = source
        self.problems: list[Diagnostic] = []

    @property
    def token(self) -> Token:
        return self.tokens[self.pos]

    def peek(self, ahead: int = 1) -> Token:
        return self.tokens[min(self.pos + ahead, len(self.tokens) - 1)]

    def advance(self) -> Token:
        token = self.token
        if token.kind != EOF:
            self.pos += 1
        return token

    def at(self, keyword: str) -> bool:
        return self.token.keyword == keyword

    def fail(self, expected: str, *, code: str = "expected", hint: str | None = None,
             token: Token | None = None) -> Stop:
        """Record "expected X, found Y" (or the lexer's reason for a BAD token)."""
        token = token or self.token
        if token.kind == BAD:
            self.problems.append(error(self.source, token.span, token.code, token.problem,
                                       token.hint))
        else:
            self.problems.append(error(self.source, token.span, code,
                                       f"expected {expected}, found {describe(token)}", hint))
        return Stop()

    def unsupported(self, token: Token, what: str, hint: str | None = None, *,
                    plural: bool = False) -> Stop:
        """Record "WHAT is not supported" (or "are", for a plural WHAT) at `token`."""
        verb = "are" if plural else "is"
        self.problems.append(error(self.source, token.span, "not-supported",
                                   f"{what} {verb} not supported", hint))
        return Stop()

    def expect(self, kind: str, what: str | None = None) -> Token:
        if self.token.kind != kind:
            raise self.fail(what or kind)
        return self.advance()

    def expect_keyword(self, keyword: str, what: str | None = None) -> Token:
        if not self.at(keyword):
            raise self.fail(what or f"`{keyword}`")
        return self.advance()

    def name(self, what: str) -> s.Name:
        token = self.token
        if token.kind != WORD or token.keyword in KEYWORDS:
            raise self.fail(what)
        self.advance()
        return s.Name(token.text, s.Span(*token.span))

    def value(self, what: str) -> s.Value:
        """A number or a named value."""
        token = self.token
        if token.kind == NUMBER:
            self.advance()
            return s.Number(token.value, token.text, s.Span(*token.span))
        if token.kind == WORD and token.keyword not in KEYWORDS:
            self.advance()
            return s.NameRef(token.text, s.Span(*token.span))
        raise self.fail(what)

    def number(self, what: str) -> s.Number:
        token = self.expect(NUMBER, what)
        return s.Number(token.value, token.text, s.Span(*token.span))

    def skip_statement(self, block: str) -> None:
        """After an error: past the next `;`, or up to the next statement or block."""
        starts = _STATEMENTS.get(block, frozenset())
        while self.token.kind != EOF:
            token = self.token
            if token.kind == SEMI:
                self.advance()
                return
            keyword = token.keyword
            if keyword in BLOCK_STARTS or keyword == ENDS.get(block):
                return
            if keyword in starts and (keyword in ("RULE", "TERM")
                                      or self.peek().kind in (COLON, ASSIGN)):
                return
            self.advance()

    def statements(self, block: str, opening: Token,
                   read: Callable[[], Any]) -> tuple[list[Any], int]:
        """Read statements with `read` until the block's END word; returns them and the
        END line. A block cut short by another block or the end of the file is an error."""
        items = []
        end = ENDS[block]
        while not self.at(end):
            if self.token.kind == EOF or self.token.keyword in BLOCK_STARTS:
                what = "RULEBLOCK" if block == "RULEBLOCK" else f"{block} block"
                self.problems.append(error(
                    self.source, self.token.span, "missing-end",
                    f"the {what} of line {opening.line} has no {end}",
                    f"found {describe(self.token)} first"))
                return items, self.token.line
            start = self.pos
            try:
                items.append(read())
            except Stop:
                if self.pos == start:
                    self.advance()
                self.skip_statement(block)
        line = self.advance().line
        return items, line
