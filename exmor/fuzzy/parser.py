"""Reads the FCL subset into a syntax tree, reporting every syntax error of the file.

A hand-written recursive-descent parser over the lexer's tokens. After an error it skips
to the end of the statement (the next `;`, or the next word that starts a statement or a
block) and goes on, so one run shows the problems of all statements, one per statement.
FCL that ExmoR does not read (other blocks, types, membership shapes, algorithms) is
reported as "… is not supported", never skipped silently. The rule block is read by
rule_parser.py.
"""

from __future__ import annotations

from exmor.fuzzy import syntax as s
from exmor.fuzzy.cursor import (BLOCK_STARTS, ENDS, KEYWORDS, METHODS, Cursor, Stop,
                                describe)
from exmor.fuzzy.lexer import (ASSIGN, BAD, COLON, COMMA, DOTDOT, EOF, LPAREN, NUMBER,
                               RPAREN, SEMI, WORD, Comment, Token, lex)
from exmor.fuzzy.problems import error
from exmor.fuzzy.rule_parser import rule_block
from exmor.fuzzy.shapes import KINDS
from exmor.language.diagnostics import Diagnostic, show
from exmor.language.text import decimal_comma_hint

_OTHER_BLOCKS = {"VAR": "END_VAR", "VAR_IN_OUT": "END_VAR", "VAR_GLOBAL": "END_VAR",
                 "VAR_EXTERNAL": "END_VAR", "VAR_TEMP": "END_VAR", "VAR_ACCESS": "END_VAR",
                 "OPTION": "END_OPTION", "FUNCTION": "END_FUNCTION"}
_READ_BLOCKS = "ExmoR reads VAR_INPUT, VAR_OUTPUT, AGGREGATE, FUZZIFY, DEFUZZIFY and RULEBLOCK"
_READ_TERMS = ("a TERM is a point list `(x, mu) …`, a singleton, or TRIAN, TRAPE, GAUSS, "
               "GBELL or SIGM and its numbers")


def parse(text: str, source: str = "<fcl>") -> tuple[s.FclFile, list[Diagnostic],
                                                      tuple[Comment, ...]]:
    """The syntax tree of `text`, its syntax errors, and its comments (for the writer)."""
    lexed = lex(text)
    parser = _Parser(lexed.tokens, source)
    tree = parser.file()
    problems = parser.problems
    unclosed = lexed.unclosed_comment
    if unclosed is not None:  # what went wrong after it is its doing: it hid the rest
        problems = [d for d in problems if (d.line, d.col) < (unclosed.line, unclosed.col)]
        closer = "*)" if unclosed.text == "(*" else "*/"
        problems.append(error(source, unclosed.span, "unclosed-comment",
                              "this comment has no end", f"close it with `{closer}`"))
    return tree, problems, lexed.comments


class _Parser(Cursor):
    """Reads the function block and every block but the RULEBLOCK."""

    # -- the file ------------------------------------------------------------------------

    def file(self) -> s.FclFile:
        start = self.token
        name = None
        if start.kind == EOF:
            self.fail("`FUNCTION_BLOCK`", hint="the file contains no function block")
        elif not self.at("FUNCTION_BLOCK"):
            self.fail("`FUNCTION_BLOCK` at the start of the file")
            self.skip_to_block()
        if self.at("FUNCTION_BLOCK"):
            self.advance()
            if self.token.kind == WORD and self.token.keyword not in KEYWORDS:
                name = self.name("a name")
        blocks: list[s.Block] = []
        while self.token.kind != EOF and not self.at("END_FUNCTION_BLOCK"):
            block = self.block()
            if block is not None:
                blocks.append(block)
        end_line = self.token.line
        if self.at("END_FUNCTION_BLOCK"):
            self.advance()
            self.after_end()
        elif start.keyword == "FUNCTION_BLOCK":
            self.problems.append(error(self.source, self.token.span, "missing-end",
                                       "the function block has no END_FUNCTION_BLOCK"))
        return s.FclFile(self.source, name, tuple(blocks), s.Span(*start.span), end_line)

    def after_end(self) -> None:
        token = self.token
        if token.kind == EOF:
            return
        if token.keyword == "FUNCTION_BLOCK":
            self.unsupported(token, "a second FUNCTION_BLOCK", "one controller per file")
        elif token.kind == BAD:
            self.fail("the end of the file")
        else:
            self.problems.append(error(self.source, token.span, "trailing-text",
                                       "expected the end of the file after "
                                       f"END_FUNCTION_BLOCK, found {describe(token)}",
                                       "a file holds one function block"))

    def block(self) -> s.Block | None:
        token, start = self.token, self.pos
        keyword = token.keyword
        try:
            if keyword in ("VAR_INPUT", "VAR_OUTPUT"):
                return self.var_block(keyword)
            if keyword == "AGGREGATE":
                return self.aggregate_block()
            if keyword in ("FUZZIFY", "DEFUZZIFY"):
                return self.variable_block(keyword)
            if keyword == "RULEBLOCK":
                return rule_block(self)
            if keyword in _OTHER_BLOCKS:
                self.unsupported(token, f"{keyword} blocks", _READ_BLOCKS, plural=True)
                self.advance()
                self.skip_to_end(_OTHER_BLOCKS[keyword])
                return None
            raise self.fail("a block (VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK)")
        except Stop:
            if self.pos == start:
                self.advance()
            self.skip_to_block()
            return None

    def skip_to_end(self, end: str) -> None:
        """Past the `end` word of an unsupported block (or up to the next block)."""
        start = self.pos
        while self.token.kind != EOF and not self.at(end):
            self.advance()
        if self.at(end):
            self.advance()
        else:
            self.pos = start
            self.skip_to_block()

    def skip_to_block(self) -> None:
        while self.token.kind != EOF and self.token.keyword not in BLOCK_STARTS \
                and self.token.keyword not in _OTHER_BLOCKS:
            self.advance()

    # -- VAR_INPUT, VAR_OUTPUT, AGGREGATE --------------------------------------------------

    def var_block(self, kind: str) -> s.VarBlock:
        start = self.advance()
        declarations, end_line = self.statements(kind, start, self.declaration)
        return s.VarBlock(kind, tuple(declarations), s.Span(*start.span), end_line)

    def declaration(self) -> s.Declaration:
        first = self.token
        name = self.name("a variable name such as `ir0`")
        if self.token.kind == COMMA:
            raise self.unsupported(self.token, "declaring several variables with `,`",
                                   "write one `name : REAL;` per variable")
        self.expect(COLON, f"`:` after {show(name.text)}")
        kind = self.token
        if kind.keyword != "REAL":
            if kind.kind == WORD:
                raise self.unsupported(kind, f"the type {show(kind.text)}",
                                       "inputs and outputs are REAL")
            raise self.fail("the type `REAL`")
        self.advance()
        if self.token.kind == ASSIGN:
            raise self.unsupported(self.token, "an initial value")
        if self.at("RANGE"):
            raise self.unsupported(self.token, "a RANGE in a VAR block",
                                   "write `RANGE := (a .. b);` in the FUZZIFY or DEFUZZIFY "
                                   "block")
        last = self.expect(SEMI, "`;`")
        return s.Declaration(name, s.Span(first.line, first.col, last.end_col
                                          if last.line == first.line else first.end_col))

    def aggregate_block(self) -> s.AggregateBlock:
        start = self.advance()
        aggregates, end_line = self.statements("AGGREGATE", start, self.aggregate)
        return s.AggregateBlock(tuple(aggregates), s.Span(*start.span), end_line)

    def aggregate(self) -> s.Aggregate:
        first = self.token
        name = self.name("the name of an aggregate input, e.g. `left`")
        self.expect(ASSIGN, f"`:=` after {show(name.text)}")
        token = self.token
        function = None
        if token.kind == WORD and self.peek().kind == LPAREN:
            if token.keyword not in ("MIN", "MAX"):
                raise self.unsupported(token, f"the function {show(token.text)}",
                                       "an aggregate is MIN(…), MAX(…) or one variable")
            function = token.keyword
            self.advance()
            self.advance()
            arguments = [self.name("a variable such as `ir0`")]
            while self.token.kind == COMMA:
                self.advance()
                arguments.append(self.name("a variable after `,`"))
            self.expect(RPAREN, "`,` or `)`")
        elif token.kind == NUMBER:
            raise self.unsupported(token, "a constant aggregate",
                                   "an aggregate is MIN(…), MAX(…) or one variable")
        else:
            arguments = [self.name("MIN(…), MAX(…) or a variable")]
        self.expect(SEMI, "`;`")
        return s.Aggregate(name, function, tuple(arguments), s.Span(*first.span))

    # -- FUZZIFY, DEFUZZIFY ----------------------------------------------------------------

    def variable_block(self, kind: str) -> s.VariableBlock:
        start = self.advance()
        variable = self.name(f"the name of the variable after {kind}")
        settings, end_line = self.statements(kind, start, lambda: self.setting(kind))
        return s.VariableBlock(kind, variable, tuple(settings), s.Span(*start.span), end_line)

    def setting(self, block: str) -> s.Setting:
        token = self.token
        keyword = token.keyword
        if keyword == "TERM":
            return self.term(block)
        if keyword == "RANGE":
            self.advance()
            self.expect(ASSIGN, "`:=` after RANGE")
            self.expect(LPAREN, "`(` (a range is written `(a .. b)`)")
            low = self.value("the low end of the range")
            self.expect(DOTDOT, "`..` between the ends of the range")
            high = self.value("the high end of the range")
            self.expect(RPAREN, "`)`")
            self.expect(SEMI, "`;`")
            return s.Range(low, high, s.Span(*token.span))
        if keyword in ("METHOD", "DEFAULT") and block == "FUZZIFY":
            raise self.unsupported(token, f"{keyword} in a FUZZIFY block",
                                   "it belongs in the DEFUZZIFY block of an output")
        if keyword == "ACCU":
            raise self.unsupported(token, f"ACCU in a {block} block",
                                   "write `ACCU : MAX;` or `ACCU : BSUM;` in the RULEBLOCK")
        if keyword == "METHOD":
            self.advance()
            self.expect(COLON, "`:` after METHOD")
            method = self.token
            if method.keyword not in METHODS:
                if method.kind == WORD:
                    raise self.unsupported(method, f"METHOD {show(method.text)}",
                                           "use COG, COGS, COA, LM or RM")
                raise self.fail("COG, COGS, COA, LM or RM")
            self.advance()
            self.expect(SEMI, "`;`")
            return s.Method(method.keyword, s.Span(*token.span))
        if keyword == "DEFAULT":
            self.advance()
            self.expect(ASSIGN, "`:=` after DEFAULT")
            if self.at("NC"):
                self.advance()
                value = None
            else:
                value = self.value("a number, a named value or NC")
            self.expect(SEMI, "`;`")
            return s.Default(value, s.Span(*token.span))
        if token.kind == WORD and keyword not in KEYWORDS and self.peek().kind in (COLON,
                                                                                 ASSIGN):
            raise self.unsupported(token, f"{show(token.text)} in a {block} block")
        allowed = "TERM or RANGE" if block == "FUZZIFY" else "TERM, RANGE, METHOD or DEFAULT"
        raise self.fail(f"{allowed}, or {ENDS[block]}")

    def term(self, block: str) -> s.Term:
        start = self.advance()
        name = self.name("the name of the term after TERM")
        self.expect(ASSIGN, f"`:=` after {show(name.text)}")
        token = self.token
        if token.kind == LPAREN:
            points = []
            while self.token.kind == LPAREN:
                opening = self.advance()
                x_token = self.token
                x = self.value("a number or a named value (the point's x)")
                comma = self.expect(COMMA, "`,` between x and the degree")
                mu_token = self.token
                mu = self.number("a membership degree (a number from 0 to 1)")
                if self.token.kind == COMMA:
                    after = self.peek()
                    # (70,5, 0) is x 70 and degree 5; in (70, 0,5) the degree goes on
                    pair = ((x_token, mu_token) if _touching(x_token, comma, mu_token)
                            else (mu_token, after) if _touching(mu_token, self.token, after)
                            else None)
                    if pair is not None:
                        raise self.fail("`)`", hint=decimal_comma_hint(pair[0].text,
                                                                       pair[1].text))
                closing = self.expect(RPAREN, "`)`")
                points.append(s.Point(x, mu, s.Span(opening.line, opening.col,
                                                    closing.end_col)))
            self.expect(SEMI, "`;` or another point `(x, mu)`")
            return s.Term(name, tuple(points), None, s.Span(*start.span))
        if token.keyword in KINDS:
            return s.Term(name, None, None, s.Span(*start.span), self.shorthand())
        if token.kind == WORD and token.keyword not in KEYWORDS \
                and self.peek().kind not in (SEMI, EOF):
            raise self.unsupported(token, f"the membership function {show(token.text)}",
                                   _READ_TERMS)
        value = self.value("points `(x, mu) …` or a singleton value")
        if block == "FUZZIFY":
            raise self.unsupported(token, "a singleton term of an input",
                                   "it would match one exact value only; use points")
        self.expect(SEMI, "`;`")
        return s.Term(name, None, value, s.Span(*start.span))

    def shorthand(self) -> s.Shorthand:
        """`TRIAN 0 25 50;`: the kind and its numbers (or named values), up to the `;`."""
        word = self.advance()
        kind = KINDS[word.keyword]
        parameters: list[s.Value] = []
        while self.token.kind == NUMBER or (self.token.kind == WORD
                                            and self.token.keyword not in KEYWORDS):
            parameters.append(self.value("a number"))
        if self.token.kind != SEMI:
            raise self.fail("a number or `;`", hint="the numbers of a shorthand are "
                            "separated by spaces" if self.token.kind == COMMA else None)
        needed = len(kind.parameters)
        if len(parameters) != needed:
            self.problems.append(error(self.source, word.span, "bad-shape",
                                       f"{word.keyword} needs {needed} numbers, got "
                                       f"{len(parameters)}", kind.usage))
            raise Stop()
        self.advance()
        return s.Shorthand(word.keyword, tuple(parameters), s.Span(*word.span))


def _touching(number: Token, comma: Token, other: Token) -> bool:
    """Two numbers with a comma between them and no space: a decimal comma (`70,5`)."""
    return number.kind == NUMBER and other.kind == NUMBER and comma.kind == COMMA \
        and number.line == comma.line == other.line \
        and number.end_col == comma.col and comma.end_col == other.col
