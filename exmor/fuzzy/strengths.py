"""Compiles the rules' conditions into one Python function: term degrees -> strengths.

Calling a closure per rule and per operator costs about a third of a microsecond each; a
controller of 27 rules would spend most of its time there. So the conditions become the
source of a single function, written from the model's indices and weights only (never
from user text), and compiled once:

    def strengths(m):
        return (
            min(m[0], m[3], m[6]),  # R1
            (1.0 - m[1]) * 0.5,  # R2
        )

`m` is the list of every input term's degree, input by input in file order.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from exmor.fuzzy.model import ConditionModel, FuzzyModel

Strengths = Callable[[Sequence[float]], tuple[float, ...]]


def strengths_source(model: FuzzyModel) -> str:
    """The source of the function (also handy for reading what a controller does)."""
    offsets, flat = [], 0
    for i in model.inputs:
        offsets.append(flat)
        flat += len(i.terms)
    lines = ["def strengths(m):", "    return ("]
    for rule in model.rules:
        text = _expression(rule.condition, offsets, model.and_)
        if rule.weight != 1.0:
            text = f"{text} * {rule.weight!r}"
        lines.append(f"        {text},  # {rule.label}")
    lines.append("    )")
    return "\n".join(lines) + "\n"


def compile_strengths(model: FuzzyModel) -> Strengths:
    """The compiled function for `model`'s rules."""
    namespace: dict[str, object] = {}
    exec(compile(strengths_source(model), "<fuzzy rules>", "exec"), namespace)  # noqa: S102
    return namespace["strengths"]  # type: ignore[return-value]


def _expression(node: ConditionModel, offsets: list[int], and_: str) -> str:
    kind = node[0]
    if kind == "is":
        _, i, t, negated = node  # type: ignore[misc]
        k = offsets[i] + t
        return f"(1.0 - m[{k}])" if negated else f"m[{k}]"
    if kind == "not":
        return f"(1.0 - {_expression(node[1], offsets, and_)})"  # type: ignore[arg-type]
    parts = [_expression(o, offsets, and_) for o in _flatten(node, kind)]
    if kind == "and":
        return f"min({', '.join(parts)})" if and_ == "MIN" else f"({' * '.join(parts)})"
    if and_ == "MIN":
        return f"max({', '.join(parts)})"
    # the probabilistic sum a + b - ab, for any number of operands: 1 - (1-a)(1-b)…
    return "(1.0 - " + " * ".join(f"(1.0 - {p})" for p in parts) + ")"


def _flatten(node: ConditionModel, kind: str) -> list[ConditionModel]:
    """The operands of a chain of one operator: a AND (b AND c) -> [a, b, c] (AND and OR
    are associative for MIN/MAX and PROD/ASUM alike)."""
    if node[0] != kind:
        return [node]
    return _flatten(node[1], kind) + _flatten(node[2], kind)  # type: ignore[arg-type]
