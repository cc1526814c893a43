"""A checked fuzzy controller made ready to run, and the trace of one evaluation.

Like a rule program (`exmor.rules.Program`), a `FuzzyProgram` is immutable and bound to
one set of named values; `rebind` builds the same controller with other values without
reading the text again (the slot does this when the options change).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from itertools import compress
from typing import NamedTuple

from exmor.fuzzy import syntax as s
from exmor.fuzzy.binder import bind
from exmor.fuzzy.checker import Layout
from exmor.fuzzy.engine import Evaluator
from exmor.fuzzy.lexer import Comment
from exmor.fuzzy.model import FuzzyModel
from exmor.language.diagnostics import RulesError
from exmor.language.names import NamedValues
from exmor.language.vocabulary import VARIABLES


class FuzzyTrace(NamedTuple):
    """One evaluation, for the GUI and the log: every rule's strength, the inputs as the
    rules saw them, the command, and which outputs fell back to their DEFAULT."""

    rules: tuple[str, ...]  # rule labels ("R1", …) in file order
    strengths: tuple[float, ...]  # firing strength of each rule, WITH weight applied
    inputs: tuple[tuple[str, float], ...]  # each VAR_INPUT after aggregating and clipping
    v: float  # mm/s (0 when the file has no output v)
    phi: float  # deg/s, positive turns right (0 when the file has no output phi)
    defaulted: tuple[str, ...]  # outputs no rule gave anything: DEFAULT (or NC) used
    silent: bool  # no rule fired at all: the level proposes nothing
    fired: str | None  # the strongest rule (the first of equals); None when silent
    visited: tuple[str, ...]  # the rules with a non-zero strength, in file order

    def strength(self, label: str) -> float:
        """The strength of the rule labelled `label` (KeyError if there is none)."""
        try:
            return self.strengths[self.rules.index(label)]
        except ValueError:
            raise KeyError(label) from None

    def by_rule(self) -> dict[str, float]:
        return dict(zip(self.rules, self.strengths))


class FuzzyProgram:
    """An immutable, runnable fuzzy controller; build one with `compile_fcl`."""

    __slots__ = ("syntax", "layout", "names", "model", "comments", "_evaluator", "_labels",
                 "_input_names", "_output_names", "_v", "_phi", "reads")

    def __init__(self, syntax: s.FclFile, layout: Layout, names: NamedValues,
                 comments: tuple[Comment, ...] = (), *, model: FuzzyModel | None = None
                 ) -> None:
        """Bind a checked file to `names` (or take the `model` already bound to them);
        RulesError with the reasons when they do not fit (a missing named value, points
        out of order …)."""
        if model is None:
            model, problems = bind(layout, names, syntax.source, rebinding=True)
            if model is None:
                raise RulesError(problems)
        self.syntax = syntax
        self.layout = layout
        self.names = names
        self.model: FuzzyModel = model
        self.comments = comments
        self._evaluator = Evaluator(model)
        self._labels = tuple(rule.label for rule in model.rules)
        self._input_names = tuple(i.name for i in model.inputs)
        self._output_names = tuple(o.name for o in model.outputs)
        self._v = self._output_names.index("v") if "v" in self._output_names else None
        self._phi = self._output_names.index("phi") if "phi" in self._output_names else None
        self.reads: frozenset[str] = frozenset(self._evaluator.reads)
        """The rule variables the controller needs on every evaluation."""

    @property
    def source(self) -> str:
        return self.syntax.source

    @property
    def name(self) -> str | None:
        """The FUNCTION_BLOCK's name."""
        return None if self.syntax.name is None else self.syntax.name.text

    @property
    def rules(self) -> tuple[str, ...]:
        """The rule labels, in file order."""
        return self._labels

    @property
    def rule_count(self) -> int:
        return len(self._labels)

    @property
    def uses(self) -> frozenset[tuple[str, str]]:
        """(category, word) of every named value the controller uses."""
        found = set()
        categories = {i.name: i.category for i in self.layout.inputs}
        categories.update({o.name: VARIABLES[o.name].category for o in self.layout.outputs})
        for block in self.syntax.of_kind(s.VariableBlock):
            category = categories.get(block.variable.text)
            for value in _values(block):
                if isinstance(value, s.NameRef) and category is not None:
                    found.add((category, value.word))
        return frozenset(found)

    def rebind(self, names: NamedValues) -> FuzzyProgram:
        """The same controller with other named values (RulesError if they do not fit)."""
        return FuzzyProgram(self.syntax, self.layout, names, self.comments)

    def missing_inputs(self, available: Iterable[str]) -> frozenset[str]:
        """The rule variables the controller reads that `available` lacks."""
        return self.reads - frozenset(available)

    def evaluate(self, inputs: Mapping[str, float],
                 previous: Mapping[str, float] | None = None) -> FuzzyTrace:
        """One tick. `previous` ({"v": …, "phi": …}) is what DEFAULT := NC keeps.
        Raises MissingInputError or NonFiniteInputError for inputs it cannot use."""
        last = None if previous is None else [previous.get(n) for n in self._output_names]
        result = self._evaluator.evaluate(inputs, last)
        strengths = result.strengths
        labels = self._labels
        visited = tuple(compress(labels, strengths))  # strengths are >= 0: 0 is false
        fired = labels[strengths.index(max(strengths))] if visited else None
        outputs = result.outputs
        v = 0.0 if self._v is None else outputs[self._v]
        phi = 0.0 if self._phi is None else outputs[self._phi]
        return FuzzyTrace(labels, strengths, tuple(zip(self._input_names, result.inputs)),
                          v, phi, tuple(compress(self._output_names, result.defaulted)),
                          not visited, fired, visited)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, FuzzyProgram):
            return NotImplemented
        return self.syntax == other.syntax and self.names == other.names

    def __hash__(self) -> int:
        return hash(self.syntax)

    def __reduce__(self) -> tuple[type[FuzzyProgram], tuple[object, ...]]:
        """Pickled as its tree and named values (the compiled evaluator is rebuilt), so a
        controller can go to another process."""
        return (FuzzyProgram, (self.syntax, self.layout, self.names, self.comments))

    def __repr__(self) -> str:
        return f"<FuzzyProgram {self.source!r}: {self.rule_count} rules>"


def _values(block: s.VariableBlock) -> Iterable[s.Value]:
    for setting in block.settings:
        if isinstance(setting, s.Term):
            if setting.singleton is not None:
                yield setting.singleton
            for point in setting.points or ():
                yield point.x
            if setting.shorthand is not None:
                yield from setting.shorthand.parameters
        elif isinstance(setting, s.Range):
            yield setting.low
            yield setting.high
        elif isinstance(setting, s.Default) and setting.value is not None:
            yield setting.value
