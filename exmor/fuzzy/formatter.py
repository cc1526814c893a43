"""Writes a fuzzy controller back as canonical FCL, comments kept.

Canonical means: keywords in capitals, one statement per line, blocks in file order with
one blank line between them, statements indented by four spaces, `name : REAL;`,
`TERM t := (x, mu) (x, mu);`, `TERM t := TRIAN a b c;`, `RANGE := (a .. b);`,
`METHOD : COG;`, conditions with only the parentheses their meaning needs, numbers in their shortest exact form. A comment on a
line of its own stays before the statement that followed it; a comment after a statement
stays after it, two spaces on. Formatting formatted text changes nothing, and the
formatted text reads back to an equal controller.
"""

from __future__ import annotations

from collections.abc import Sequence

from exmor.fuzzy import syntax as s
from exmor.fuzzy.lexer import Comment
from exmor.fuzzy.program import FuzzyProgram
from exmor.language.text import format_number

INDENT = "    "


def format_value(value: s.Value) -> str:
    return value.word if isinstance(value, s.NameRef) else format_number(value.value)


def format_condition(node: s.Condition) -> str:
    """A condition with the parentheses that keep its tree: NOT binds tighter than AND,
    AND tighter than OR; both chain to the left."""
    return _condition(node)[0]


def format_fcl(source: FuzzyProgram | s.FclFile,
               comments: Sequence[Comment] | None = None) -> str:
    """The canonical text of a controller (a program, or a syntax tree and its comments)."""
    if isinstance(source, FuzzyProgram):
        tree = source.syntax
        comments = source.comments if comments is None else comments
    else:
        tree = source
    lines = _Lines(list(comments or ()))
    header = "FUNCTION_BLOCK" + (f" {tree.name.text}" if tree.name else "")
    lines.add(tree.span.line, tree.span.line, 0, header)
    for block in tree.blocks:
        lines.blank()
        _block(lines, block)
    lines.blank()
    lines.add(tree.end_line, tree.end_line, 0, "END_FUNCTION_BLOCK")
    return lines.text()


def _block(lines: _Lines, block: s.Block) -> None:
    line = block.span.line
    if isinstance(block, s.VarBlock):
        lines.add(line, line, 0, block.kind)
        for d in block.declarations:
            lines.add(d.span.line, d.span.line, 1, f"{d.name.text} : REAL;")
        lines.add(block.end_line, block.end_line, 0, "END_VAR", comment_depth=1)
    elif isinstance(block, s.AggregateBlock):
        lines.add(line, line, 0, "AGGREGATE")
        for a in block.aggregates:
            arguments = ", ".join(n.text for n in a.arguments)
            value = f"{a.function}({arguments})" if a.function else arguments
            lines.add(a.span.line, a.span.line, 1, f"{a.name.text} := {value};")
        lines.add(block.end_line, block.end_line, 0, "END_AGGREGATE", comment_depth=1)
    elif isinstance(block, s.VariableBlock):
        lines.add(line, line, 0, f"{block.kind} {block.variable.text}")
        for setting in block.settings:
            lines.add(setting.span.line, setting.span.line, 1, _setting(setting))
        lines.add(block.end_line, block.end_line, 0, f"END_{block.kind}", comment_depth=1)
    else:
        lines.add(line, line, 0, "RULEBLOCK" + (f" {block.name.text}" if block.name else ""))
        for item in block.items:
            if isinstance(item, s.Operator):
                lines.add(item.span.line, item.span.line, 1,
                          f"{item.operator} : {item.algorithm};")
            else:
                lines.add(item.span.line, item.end_line, 1, _rule(item))
        lines.add(block.end_line, block.end_line, 0, "END_RULEBLOCK", comment_depth=1)


def _setting(setting: s.Setting) -> str:
    if isinstance(setting, s.Term):
        if setting.singleton is not None:
            shape = format_value(setting.singleton)
        elif setting.shorthand is not None:
            shape = " ".join([setting.shorthand.kind,
                              *(format_value(p) for p in setting.shorthand.parameters)])
        else:
            shape = " ".join(f"({format_value(p.x)}, {format_number(p.mu.value)})"
                             for p in setting.points or ())
        return f"TERM {setting.name.text} := {shape};"
    if isinstance(setting, s.Range):
        return f"RANGE := ({format_value(setting.low)} .. {format_value(setting.high)});"
    if isinstance(setting, s.Method):
        return f"METHOD : {setting.name};"
    value = "NC" if setting.value is None else format_value(setting.value)
    return f"DEFAULT := {value};"


def _rule(rule: s.Rule) -> str:
    conclusions = ", ".join(f"{c.variable.text} IS {c.term.text}" for c in rule.conclusions)
    weight = "" if rule.weight is None else f" WITH {format_number(rule.weight.value)}"
    return (f"RULE {rule.number} : IF {format_condition(rule.condition)} "
            f"THEN {conclusions}{weight};")


def _condition(node: s.Condition) -> tuple[str, int]:
    """The text of `node` and its binding strength: 1 OR, 2 AND, 3 NOT and tests."""
    if isinstance(node, s.Is):
        word = "IS NOT" if node.negated else "IS"
        return f"{node.variable.text} {word} {node.term.text}", 3
    if isinstance(node, s.Not):
        text, strength = _condition(node.operand)
        return f"NOT {_wrap(text, strength < 3)}", 3
    strength = 2 if isinstance(node, s.And) else 1
    left, left_strength = _condition(node.left)
    right, right_strength = _condition(node.right)
    word = " AND " if strength == 2 else " OR "
    return (_wrap(left, left_strength < strength) + word
            + _wrap(right, right_strength <= strength)), strength


def _wrap(text: str, needed: bool) -> str:
    return f"({text})" if needed else text


class _Lines:
    """Output lines, each knowing the source lines it came from, so that comments can
    be put back where they stood."""

    def __init__(self, comments: list[Comment]) -> None:
        self.comments = sorted(comments, key=lambda c: (c.line, c.col))
        self.lines: list[str] = []
        self.trailing_on: dict[int, int] = {}  # source line -> index of its output line
        self.pending_blank = False

    def blank(self) -> None:
        self.pending_blank = True

    def add(self, first: int, last: int, depth: int, text: str, *,
            comment_depth: int | None = None) -> None:
        """One statement from source lines first..last; comments standing before it on
        their own lines come first (at its indentation, or at `comment_depth`)."""
        late = [c for c in self.comments if c.after_code and c.line < first]
        for comment in late:  # after a statement that spans lines: it keeps it
            self.comments.remove(comment)
            self.lines[-1] += "  " + comment.text.rstrip()
        own_line = [c for c in self.comments if not c.after_code and c.line < first]
        if self.pending_blank and self.lines:
            self.lines.append("")
        self.pending_blank = False
        for comment in own_line:
            self.comments.remove(comment)
            self.lines.append(INDENT * (depth if comment_depth is None else comment_depth)
                              + comment.text.rstrip())
        self.lines.append(INDENT * depth + text)
        trailing = [c for c in self.comments if c.after_code and first <= c.line <= last]
        for comment in trailing:
            self.comments.remove(comment)
        if trailing:
            self.lines[-1] += "  " + " ".join(c.text.rstrip() for c in trailing)

    def text(self) -> str:
        for comment in self.comments:  # after END_FUNCTION_BLOCK, or on lines no one had
            self.lines.append(comment.text.rstrip())
        return "\n".join(self.lines) + "\n"
