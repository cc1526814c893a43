"""Puts numbers into a checked controller: named values, ranges, point order.

A point's x, a singleton, a RANGE end and a DEFAULT may be a named value; it is looked up
in the category of the block's variable (`ir` for ir0..ir7 and their aggregates, `v` for
v, …), so changing `close` in the options moves every term that uses it. Because new
named values can put points out of order, everything that depends on them is checked
here, again on every re-binding, and a controller is only built when all of it holds.
"""

from __future__ import annotations

from exmor.fuzzy import syntax as s
from exmor.fuzzy.checker import Layout
from exmor.fuzzy.model import (ConditionModel, FuzzyModel, InputModel, OutputModel,
                               RuleModel, Shape)
from exmor.fuzzy.problems import a, error, suggest
from exmor.fuzzy.shapes import (KINDS, is_bounded, number_text, shape_problem,
                               turning_points)
from exmor.language.diagnostics import Diagnostic, show
from exmor.language.names import NamedValues
from exmor.language.vocabulary import CATEGORIES, VARIABLES


def bind(layout: Layout, names: NamedValues, source: str, *,
         rebinding: bool = False) -> tuple[FuzzyModel | None, list[Diagnostic]]:
    """The model of `layout` with `names`, or None and the reasons. `rebinding` words a
    missing name as "no longer" a named value (the names changed under a running file)."""
    binder = _Binder(names, source, rebinding, {i.name for i in layout.inputs})
    inputs = tuple(binder.input(i.name, i.category, i.sources, i.combine, i.block)
                   for i in layout.inputs)
    outputs = tuple(binder.output(o.name, o.block) for o in layout.outputs)
    if binder.problems:
        return None, binder.problems
    input_index = {i.name: n for n, i in enumerate(inputs)}
    output_index = {o.name: n for n, o in enumerate(outputs)}
    terms = {i.name: {t.name: k for k, t in enumerate(i.terms)} for i in inputs}
    terms.update({o.name: {t.name: k for k, t in enumerate(o.terms)} for o in outputs})

    def condition(node: s.Condition) -> ConditionModel:
        if isinstance(node, s.Is):
            name = node.variable.text
            return ("is", input_index[name], terms[name][node.term.text], node.negated)
        if isinstance(node, s.Not):
            return ("not", condition(node.operand))
        kind = "and" if isinstance(node, s.And) else "or"
        return (kind, condition(node.left), condition(node.right))

    rules = tuple(RuleModel(
        rule.label, condition(rule.condition),
        tuple((output_index[c.variable.text], terms[c.variable.text][c.term.text])
              for c in rule.conclusions),
        1.0 if rule.weight is None else rule.weight.value) for rule in layout.rules)
    operators = layout.operators
    return FuzzyModel(inputs, outputs, rules, operators["AND"], operators["ACT"],
                      operators["ACCU"]), []


class _Binder:
    """Resolves the values of one layout's blocks, collecting every problem."""

    def __init__(self, names: NamedValues, source: str, rebinding: bool,
                 inputs: set[str]) -> None:
        self.names = names
        self.source = source
        self.rebinding = rebinding
        self.inputs = inputs
        self.problems: list[Diagnostic] = []

    def error(self, span: tuple[int, int, int], code: str, message: str,
              hint: str | None = None) -> None:
        self.problems.append(error(self.source, span, code, message, hint))

    def input(self, name: str, category: str, sources: tuple[str, ...], combine: str | None,
              block: s.VariableBlock) -> InputModel:
        terms = tuple(self.shape(term, name, category) for term in block.terms)
        low, high = self.range(block, name, category, terms)
        return InputModel(name, category, sources, combine, low, high, terms)

    def output(self, name: str, block: s.VariableBlock) -> OutputModel:
        category = VARIABLES[name].category
        terms = tuple(self.shape(term, name, category) for term in block.terms)
        low, high = self.range(block, name, category, terms)
        method = block.first(s.Method)
        singletons = any(term.is_singleton for term in block.terms)
        method_name = method.name if isinstance(method, s.Method) else (
            "COGS" if singletons else "COG")
        if not singletons and low >= high and block.first(s.Range) is None \
                and all(is_bounded(term) for term in terms):  # else range() said it
            self.error(block.variable.span, "bad-range",
                       f"the terms of {show(name)} span no range",
                       "give it a RANGE := (a .. b)")
        default = block.first(s.Default)
        value: float | None = 0.0
        if isinstance(default, s.Default) and default.value is None:
            value = None
        elif isinstance(default, s.Default):
            value = self.value(default.value, name, category) or 0.0
        return OutputModel(name, low, high, method_name, value, terms)

    def shape(self, term: s.Term, variable: str, category: str) -> Shape:
        if term.singleton is not None:
            x = self.value(term.singleton, variable, category)
            return Shape(term.name.text, (0.0 if x is None else x,), (1.0,))
        if term.shorthand is not None:
            return self.shorthand(term.name.text, term.shorthand, variable, category)
        assert term.points is not None
        xs: list[float] = []
        mus: list[float] = []
        before: s.Value | None = None
        for point in term.points:
            x = self.value(point.x, variable, category)
            if x is None:
                return Shape(term.name.text, (0.0,), (0.0,))
            mu = point.mu.value
            if not 0 <= mu <= 1:
                self.error(point.mu.span, "bad-points",
                           f"a membership degree is from 0 to 1, not {point.mu.text}")
            if xs and x <= xs[-1]:
                self.error(point.x.span, "bad-points",
                           f"the points of {show(term.name.text)} must go from left to "
                           f"right: {self.written(point.x, x)} does not come after "
                           f"{self.written(before, xs[-1])}")
            before = point.x
            xs.append(x)
            mus.append(mu)
        return Shape(term.name.text, tuple(xs), tuple(mus))

    def shorthand(self, name: str, shorthand: s.Shorthand, variable: str,
                  category: str) -> Shape:
        """TRIAN, TRAPE, GAUSS, GBELL or SIGM with its numbers checked; a slope or a gain
        has no unit, so it cannot be a named value of the variable."""
        kind = KINDS[shorthand.kind]
        values: list[float] = []
        for parameter, label, on_axis in zip(shorthand.parameters, kind.parameters,
                                             kind.on_axis):
            if isinstance(parameter, s.NameRef) and not on_axis:
                self.error(parameter.span, "bad-shape",
                           f"the {label} of {shorthand.kind} has no unit: write a number, "
                           f"not the named value {show(parameter.word)}", kind.usage)
                return Shape(name, (0.0,), (0.0,))
            value = self.value(parameter, variable, category)
            if value is None:
                return Shape(name, (0.0,), (0.0,))
            values.append(value)
        problem = shape_problem(shorthand.kind, values,
                                [self.written(p, v) for p, v in zip(shorthand.parameters,
                                                                    values)])
        if problem is not None:
            self.error(shorthand.span, "bad-shape", problem, kind.usage)
        return Shape(name, turning_points(shorthand.kind, values), (), shorthand.kind,
                     tuple(values))

    def range(self, block: s.VariableBlock, variable: str, category: str,
              terms: tuple[Shape, ...]) -> tuple[float, float]:
        """The RANGE, or else the span of the terms' points."""
        xs = [x for term in terms for x in term.xs]
        given = block.first(s.Range)
        if not isinstance(given, s.Range):
            endless = next((syntax for term, syntax in zip(terms, block.terms)
                            if not is_bounded(term)), None)
            if endless is not None and endless.shorthand is not None:
                self.error(endless.shorthand.span, "bad-range",
                           f"{show(variable)} has no RANGE, and the {endless.shorthand.kind} "
                           f"term {show(endless.name.text)} has no ends to stand for one",
                           "give it a RANGE := (a .. b)")
            return (min(xs), max(xs)) if xs else (0.0, 0.0)
        low = self.value(given.low, variable, category)
        high = self.value(given.high, variable, category)
        if low is None or high is None:
            return 0.0, 0.0
        if low >= high:
            self.error(given.span, "bad-range",
                       f"the RANGE of {show(variable)} is empty: {self.written(given.low, low)}"
                       f" is not below {self.written(given.high, high)}")
            return low, high
        for term, syntax in zip(terms, block.terms):
            if syntax.shorthand is not None:  # its feet may lie beyond: it is cut there
                continue
            values = (syntax.points and [p.x for p in syntax.points]) or [syntax.singleton]
            for x, written in zip(term.xs, values):
                if not low <= x <= high:
                    self.error(written.span, "bad-range",
                               f"{self.written(written, x)} lies outside the RANGE "
                               f"({number_text(low)} .. {number_text(high)}) of "
                               f"{show(variable)}")
        return low, high

    def written(self, value: s.Value | None, number: float) -> str:
        """How a message shows a value: `close` (50), or 50."""
        if isinstance(value, s.NameRef):
            return f"{show(value.word)} ({number_text(number)})"
        return number_text(number)

    def value(self, value: s.Value, variable: str, category: str) -> float | None:
        """The number `value` stands for; None (and a diagnostic) when it has none."""
        if isinstance(value, s.Number):
            return value.value
        word = value.word
        found = self.names.get(category, word)
        if found is not None:
            return found
        noun = CATEGORIES[category].noun
        if word in VARIABLES or word in self.inputs:
            self.problems.append(error(
                self.source, value.span, "not-supported",
                f"a variable ({show(word)}) as a number is not supported",
                "use a number or a named value"))
        elif self.rebinding:
            self.error(value.span, "name-gone", f"{show(word)} is no longer a named {noun}",
                       "the named values changed; define it again or change the file")
        elif self.names.categories_of(word):
            other = CATEGORIES[self.names.categories_of(word)[0]].noun
            known = ", ".join(self.names.names(category))
            self.error(value.span, "category-mismatch",
                       f"{show(word)} is {a(other)}, but {show(variable)} is {a(noun)}",
                       f"{CATEGORIES[category].plural} are: {known}" if known else None)
        else:
            known = self.names.names(category)
            hint = suggest(word, known) or (
                f"the named {CATEGORIES[category].plural} are: {', '.join(known)}"
                if known else f"there are no named {CATEGORIES[category].plural}")
            self.error(value.span, "unknown-name", f"unknown named value {show(word)}", hint)
        return None
