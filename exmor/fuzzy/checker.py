"""Checks what a parsed FCL file means: its variables, blocks, terms and rules.

Everything that does not depend on the named values is checked here (the RULEBLOCK in
rule_checker.py), once; the numbers (named values, point order, ranges) are checked when
they are bound (binder.py), because new named values can break them. The result is a `Layout`: which rule variables each input
reads and how, and the blocks that give each variable its terms.
"""

from __future__ import annotations

import re
from collections.abc import Collection
from dataclasses import dataclass
from typing import NamedTuple

from exmor.fuzzy import syntax as s
from exmor.fuzzy.problems import a, error, suggest
from exmor.fuzzy.rule_checker import RuleChecker
from exmor.language.diagnostics import Diagnostic, show
from exmor.language.vocabulary import (CATEGORIES, GOAL_VARIABLES, OUTPUTS, SENSOR_COUNT,
                                       SENSOR_FAMILIES, VARIABLES)

_SENSOR = re.compile(r"(ir|amb|raw)(\d+)\Z")


class _Reading(NamedTuple):
    name: str
    category: str
    sources: tuple[str, ...]
    combine: str | None


@dataclass(frozen=True)
class InputLayout:
    """One VAR_INPUT: the rule variables it reads and how it combines them."""

    name: str
    category: str  # key of exmor.language.vocabulary.CATEGORIES
    sources: tuple[str, ...]  # rule variables
    combine: str | None  # "MIN", "MAX", or None for one variable read as it is
    block: s.VariableBlock


@dataclass(frozen=True)
class OutputLayout:
    name: str  # "v" or "phi"
    block: s.VariableBlock


@dataclass(frozen=True)
class Layout:
    """A file that passed the check: what the binder and the engine work from."""

    inputs: tuple[InputLayout, ...]
    outputs: tuple[OutputLayout, ...]
    operators: dict[str, str]  # AND, OR, ACT, ACCU -> algorithm
    rules: tuple[s.Rule, ...]


def check(tree: s.FclFile, *, available: Collection[str] | None = None,
          level: str | None = None) -> tuple[Layout | None, list[Diagnostic]]:
    """The layout of `tree` (None when it has errors) and every problem found.
    `available` lists the rule variables the level gives (None: all of them)."""
    checker = _Checker(tree, None if available is None else frozenset(available), level)
    layout = checker.run()
    problems = checker.problems
    if any(d.is_error for d in problems):
        layout = None
    return layout, problems


class _Checker:
    """One check of one file: the declarations, the aggregates, the FUZZIFY and DEFUZZIFY
    blocks, then the RULEBLOCK (rule_checker.py)."""

    def __init__(self, tree: s.FclFile, available: frozenset[str] | None,
                 level: str | None) -> None:
        self.tree = tree
        self.source = tree.source
        self.available = available
        self.level = level
        self.problems: list[Diagnostic] = []

    def error(self, span: tuple[int, int, int], code: str, message: str,
              hint: str | None = None) -> None:
        self.problems.append(error(self.source, span, code, message, hint))

    def run(self) -> Layout | None:
        inputs = self.declared("VAR_INPUT")
        outputs = self.declared("VAR_OUTPUT")
        for name, declaration in list(outputs.items()):
            if name in inputs:
                first = inputs[name].span.line
                self.error(declaration.name.span, "duplicate",
                           f"{show(name)} is declared twice (first on line {first})",
                           "a variable is an input or an output, not both")
                del outputs[name]
        aggregates = self.aggregates(inputs)
        input_layouts = self.inputs(inputs, aggregates)
        self.outputs(outputs)
        blocks = {"FUZZIFY": self.variable_blocks("FUZZIFY", inputs, outputs),
                  "DEFUZZIFY": self.variable_blocks("DEFUZZIFY", outputs, inputs)}
        for block in blocks["DEFUZZIFY"].values():
            self.method(block)
        rule_checker = RuleChecker(self.tree, self.problems, inputs, outputs, blocks)
        operators, rules = rule_checker.run()
        if not outputs and not any(d.code == "not-an-output" for d in self.problems):
            self.error(self.tree.span, "missing-block",
                       "the function block has no output",
                       "declare `v` and/or `phi` in VAR_OUTPUT")
        if any(d.is_error for d in self.problems):
            return None
        rule_checker.unused()
        layouts = tuple(InputLayout(i.name, i.category, i.sources, i.combine,
                                    blocks["FUZZIFY"][i.name]) for i in input_layouts)
        return Layout(layouts,
                      tuple(OutputLayout(name, blocks["DEFUZZIFY"][name])
                            for name in outputs if name in OUTPUTS),
                      operators, rules)

    # -- declarations --------------------------------------------------------------------

    def declared(self, kind: str) -> dict[str, s.Declaration]:
        found: dict[str, s.Declaration] = {}
        for declaration in self.tree.declarations(kind):
            name = declaration.name.text
            if name in found:
                self.error(declaration.name.span, "duplicate",
                           f"{show(name)} is declared twice (first on line "
                           f"{found[name].span.line})")
            else:
                found[name] = declaration
        return found

    def aggregates(self, inputs: dict[str, s.Declaration]) -> dict[str, s.Aggregate]:
        found: dict[str, s.Aggregate] = {}
        for aggregate in self.tree.aggregates:
            name = aggregate.name.text
            if name in found:
                self.error(aggregate.name.span, "duplicate",
                           f"the aggregate {show(name)} is defined twice (first on line "
                           f"{found[name].span.line})")
                continue
            if name in VARIABLES:
                self.error(aggregate.name.span, "bad-aggregate",
                           f"{show(name)} is a rule variable; an aggregate needs a name "
                           "of its own", "e.g. `left`, `front`, `nearest`")
                continue
            if name not in inputs:
                self.error(aggregate.name.span, "bad-aggregate",
                           f"the aggregate {show(name)} is not declared in VAR_INPUT",
                           f"add `{name} : REAL;` to VAR_INPUT")
            found[name] = aggregate
        return found

    def inputs(self, inputs: dict[str, s.Declaration],
               aggregates: dict[str, s.Aggregate]) -> list[_Reading]:
        layouts = []
        for name, declaration in inputs.items():
            span = declaration.name.span
            if name in aggregates:
                layout = self.aggregate_layout(aggregates[name])
            elif name in VARIABLES:
                self.offered(name, span)
                layout = _Reading(name, VARIABLES[name].category, (name,), None)
            else:
                self.unknown_variable(name, span, aggregates=True)
                continue
            if layout is not None:
                layouts.append(layout)
        return layouts

    def aggregate_layout(self, aggregate: s.Aggregate) -> _Reading | None:
        categories: dict[str, str] = {}
        ok = True
        for argument in aggregate.arguments:
            name = argument.text
            if name not in VARIABLES:
                ok = False
                if _SENSOR.match(name) or name not in self.tree_inputs():
                    self.unknown_variable(name, argument.span, aggregates=False)
                else:
                    self.error(argument.span, "bad-aggregate",
                               f"{show(name)} is not a rule variable",
                               "an aggregate combines rule variables such as `ir0`")
                continue
            ok = self.offered(name, argument.span) and ok
            categories.setdefault(VARIABLES[name].category, name)
        if len(categories) > 1:
            (first_cat, first), (second_cat, second) = list(categories.items())[:2]
            self.error(aggregate.name.span, "bad-aggregate",
                       f"{show(aggregate.name.text)} mixes {show(first)}, "
                       f"{a(CATEGORIES[first_cat].noun)}, and {show(second)}, "
                       f"{a(CATEGORIES[second_cat].noun)}",
                       "an aggregate combines values of one kind")
            return None
        if not ok or not categories:
            return None
        return _Reading(aggregate.name.text, next(iter(categories)),
                        tuple(a.text for a in aggregate.arguments), aggregate.function)

    def tree_inputs(self) -> set[str]:
        return {d.name.text for d in self.tree.declarations("VAR_INPUT")}

    def offered(self, name: str, span: s.Span) -> bool:
        """Whether the level gives the rule variable `name` (an error if it does not)."""
        if self.available is None or name in self.available:
            return True
        if name in GOAL_VARIABLES:
            where = f"level `{self.level}`" if self.level else "this level"
            self.error(span, "goal-variable",
                       f"{show(name)} is {VARIABLES[name].meaning}, but {where} has no goal",
                       "goal variables work in the levels goal and explore")
        else:
            where = f"level `{self.level}`" if self.level else "this level"
            self.error(span, "not-available", f"{where} does not offer {show(name)}")
        return False

    def unknown_variable(self, name: str, span: s.Span, *, aggregates: bool) -> None:
        sensor = _SENSOR.match(name)
        if sensor:
            family = sensor.group(1)
            self.error(span, "no-such-sensor", f"there is no sensor {show(name)}",
                       f"{SENSOR_FAMILIES[family]} are `{family}0`..`{family}"
                       f"{SENSOR_COUNT - 1}`")
            return
        where = "rule variables such as `ir0`, `amb3`, `rho` or `phi`"
        hint = suggest(name, VARIABLES) or (
            f"inputs are {where}, or aggregates defined in an AGGREGATE block"
            if aggregates else f"an aggregate combines {where}")
        self.error(span, "unknown-input", f"unknown input {show(name)}", hint)

    def outputs(self, outputs: dict[str, s.Declaration]) -> None:
        for name, declaration in outputs.items():
            if name in OUTPUTS:
                continue
            if name in VARIABLES:
                message = f"{show(name)} can only be read, not set"
            else:
                message = f"{show(name)} cannot be an output"
            self.error(declaration.name.span, "not-an-output", message,
                       "the outputs are `v` (mm/s) and `phi` (deg/s)")

    # -- FUZZIFY and DEFUZZIFY -----------------------------------------------------------

    def variable_blocks(self, kind: str, own: dict[str, s.Declaration],
                        other: dict[str, s.Declaration]) -> dict[str, s.VariableBlock]:
        found: dict[str, s.VariableBlock] = {}
        section = "VAR_INPUT" if kind == "FUZZIFY" else "VAR_OUTPUT"
        for block in self.tree.variable_blocks(kind):
            name = block.variable.text
            span = block.variable.span
            if name in found:
                self.error(span, "duplicate", f"{show(name)} has a second {kind} block "
                           f"(the first is on line {found[name].span.line})")
                continue
            if name not in own:
                if name in other:
                    right = "DEFUZZIFY" if kind == "FUZZIFY" else "FUZZIFY"
                    role = "an output" if kind == "FUZZIFY" else "an input"
                    self.error(span, "wrong-direction", f"{show(name)} is {role}",
                               f"its terms go in a {right} block")
                else:
                    self.error(span, "undeclared", f"{show(name)} is not declared",
                               f"declare it in {section}: `{name} : REAL;`")
                continue
            found[name] = block
            self.settings(block)
        for name, declaration in own.items():
            if name not in found:
                self.error(declaration.name.span, "missing-block",
                           f"{show(name)} has no {kind} block", "give it its terms")
        return found

    def settings(self, block: s.VariableBlock) -> None:
        seen: dict[str, s.Span] = {}
        terms: dict[str, s.Term] = {}
        for setting in block.settings:
            if isinstance(setting, s.Term):
                name = setting.name.text
                if name in terms:
                    self.error(setting.name.span, "duplicate",
                               f"{show(block.variable.text)} has two terms {show(name)} "
                               f"(first on line {terms[name].span.line})")
                terms.setdefault(name, setting)
                continue
            word = {s.Range: "RANGE", s.Method: "METHOD", s.Default: "DEFAULT"}[type(setting)]
            if word in seen:
                self.error(setting.span, "duplicate",
                           f"{word} is given twice (first on line {seen[word].line})")
            seen.setdefault(word, setting.span)
        if not terms:
            self.error(block.variable.span, "missing-block",
                       f"{block.kind} {show(block.variable.text)} has no terms",
                       "add e.g. `TERM near := (0, 1) (50, 0);`")

    def method(self, block: s.VariableBlock) -> None:
        terms = block.terms
        singletons = [t for t in terms if t.is_singleton]
        if singletons and len(singletons) < len(terms):
            points = next(t for t in terms if not t.is_singleton)
            first = singletons[0] if singletons[0].span.line < points.span.line else points
            later = points if first is singletons[0] else singletons[0]
            self.error(later.name.span, "bad-method",
                       f"{show(block.variable.text)} mixes singletons and point lists",
                       "use singletons with METHOD : COGS, or points with the others")
            return
        method = block.first(s.Method)
        if not isinstance(method, s.Method) or not terms:
            return
        if method.name == "COGS" and not singletons:
            self.error(method.span, "bad-method", "METHOD COGS needs singleton terms",
                       "e.g. `TERM right := 90;`; point lists use COG, COA, LM or RM")
        elif method.name != "COGS" and singletons:
            self.error(method.span, "bad-method",
                       f"METHOD {method.name} needs point lists",
                       "singleton terms use METHOD : COGS")
