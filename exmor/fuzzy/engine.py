"""The evaluator: a bound controller compiled for one evaluation per control tick.

scikit-fuzzy rebuilds its rule graph on every `compute()` (milliseconds per tick), so
ExmoR compiles each controller once into plain Python and a few numpy arrays:

- fuzzification evaluates each term's function directly (no sampled universe);
- the rules' conditions become one generated Python function (strengths.py);
- outputs that are not singletons are sampled once on a grid over their RANGE that holds
  every breakpoint of every term (and samples across each curve: GAUSS, GBELL, SIGM),
  and the centroid and area integrals use exact weights for piecewise-linear functions
  on that grid (COG, COA): exact for point lists, TRIAN and TRAPE;
- LM and RM (with ACCU MAX, point lists) and COGS need no grid: they are exact.

The semantics are IEC 61131-7's, which scikit-fuzzy follows for ACT MIN and ACCU MAX; the
tests compare the two on random inputs.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from operator import itemgetter
from typing import NamedTuple

import numpy as np

from exmor.fuzzy.model import POINTS, FuzzyModel, InputModel, OutputModel, Shape
from exmor.fuzzy.shapes import degree_function, grid_points, sampled
from exmor.fuzzy.strengths import compile_strengths
from exmor.language.program import MissingInputError
from exmor.language.vocabulary import VARIABLES

GRID_POINTS = 401
"""Samples over an output's RANGE, besides the terms' own breakpoints (COG, COA, BSUM)."""

_TIE = 1e-12  # degrees this close count as equal when finding the maximum (LM, RM)


class NonFiniteInputError(ValueError):
    """An input was NaN, or infinite where infinity means nothing (only a sensor
    distance may be infinite: nothing seen)."""


class Evaluation(NamedTuple):
    """What one evaluation gives, in the model's order."""

    inputs: tuple[float, ...]  # each input after aggregating and clipping to its RANGE
    strengths: tuple[float, ...]  # each rule's firing strength, weight applied
    outputs: tuple[float, ...]
    defaulted: tuple[bool, ...]  # True: no rule gave this output anything (DEFAULT or NC)


class Evaluator:
    """One compiled controller. It keeps nothing between evaluations, so any thread may
    call `evaluate` at any time."""

    def __init__(self, model: FuzzyModel) -> None:
        self.model = model
        self._reads = tuple(sorted({name for i in model.inputs for name in i.sources}))
        self._may_be_infinite = frozenset(
            name for name in self._reads if VARIABLES[name].category == "ir")
        self._inputs = tuple(_compile_input(i) for i in model.inputs)
        self._terms = tuple((index, degree_function(term))
                            for index, i in enumerate(model.inputs) for term in i.terms)
        self._strengths = compile_strengths(model)
        self._outputs = tuple(_OutputStage(output, number, model)
                              for number, output in enumerate(model.outputs))

    @property
    def reads(self) -> tuple[str, ...]:
        """The rule variables each evaluation needs, sorted."""
        return self._reads

    def evaluate(self, inputs: Mapping[str, float],
                 previous: Sequence[float | None] | None = None) -> Evaluation:
        """One tick. `previous` holds each output's last value, for DEFAULT := NC."""
        values = self._read(inputs)
        crisp = tuple(read(values) for read in self._inputs)
        degrees = [degree(crisp[index]) for index, degree in self._terms]
        strengths = self._strengths(degrees)
        outputs: list[float] = []
        defaulted: list[bool] = []
        for number, stage in enumerate(self._outputs):
            value = stage.defuzzify(strengths)
            if value is None:
                default = stage.default
                if default is None:  # NC: no change
                    last = previous[number] if previous is not None else None
                    default = 0.0 if last is None else last
                outputs.append(default)
                defaulted.append(True)
            else:
                outputs.append(value)
                defaulted.append(False)
        return Evaluation(crisp, strengths, tuple(outputs), tuple(defaulted))

    def _read(self, inputs: Mapping[str, float]) -> dict[str, float]:
        values: dict[str, float] = {}
        for name in self._reads:
            try:
                value = float(inputs[name])
            except KeyError:
                raise MissingInputError(
                    f"the fuzzy controller reads `{name}`, but the inputs have no `{name}` "
                    "(check the controller against its level first)") from None
            if not math.isfinite(value) and not (value > 0 and name in self._may_be_infinite):
                what = "NaN (not a number)" if value != value else f"{value}"
                raise NonFiniteInputError(
                    f"input `{name}` is {what}: a fuzzy controller needs a finite number "
                    "for every input (only a sensor distance may be infinite, when nothing "
                    "is seen)")
            values[name] = value
        return values


def _compile_input(model: InputModel) -> Callable[[dict[str, float]], float]:
    """Reads the rule variables of one input, combines them and clips to the RANGE."""
    low, high = model.low, model.high
    sources = model.sources
    if model.combine is None:
        name = sources[0]
        return lambda values: min(max(values[name], low), high)
    combine = min if model.combine == "MIN" else max
    get = itemgetter(*sources)
    if len(sources) == 1:
        return lambda values: min(max(get(values), low), high)
    return lambda values: min(max(combine(get(values)), low), high)


class _OutputStage:
    """Activation, accumulation and defuzzification of one output; `defuzzify` gives the
    crisp value, or None when no rule gave the output anything."""

    def __init__(self, output: OutputModel, number: int, model: FuzzyModel) -> None:
        self.default = output.default
        self.method = output.method
        self.act = model.act
        self.accu = model.accu
        self.terms = output.terms
        self.low, self.high = output.low, output.high
        # (term, rule) for every conclusion that sets this output
        self.conclusions = tuple((term, r) for r, rule in enumerate(model.rules)
                                 for out, term in rule.conclusions if out == number)
        per_term = [tuple(r for t, r in self.conclusions if t == term)
                    for term in range(len(output.terms))]
        # Each term's degree: the maximum of its rules' strengths (ACCU MAX), or their sum.
        # MAX of clipped or scaled terms and BSUM of scaled terms need only that:
        # max_r min(s_r, mu) = min(max_r s_r, mu), sum_r s_r mu = (sum_r s_r) mu.
        self.degree_of = tuple(_degree_of(rules, self.accu) for rules in per_term)
        self.per_conclusion = self.accu == "BSUM" and self.act == "MIN"
        if output.singletons:
            self.defuzzify = self._singletons
        elif self.accu == "MAX" and self.method in ("LM", "RM") \
                and all(t.kind == POINTS for t in output.terms):
            self.defuzzify = self._extreme_of_maximum
            self.heights = tuple(max(t.mus) for t in output.terms)
        else:
            self.defuzzify = self._sampled
            self.grid = _grid(output)
            self.shapes = tuple(sampled(t, self.grid) for t in output.terms)
            self.area_weights, self.moment_weights = _integral_weights(self.grid)
            self.steps = np.diff(self.grid)

    def _degrees(self, strengths: tuple[float, ...]) -> list[float]:
        degrees = [degree(strengths) for degree in self.degree_of]
        return degrees if self.accu == "MAX" else [min(1.0, d) for d in degrees]

    def _singletons(self, strengths: tuple[float, ...]) -> float | None:
        """COGS: the singletons' positions averaged by their degrees."""
        degrees = self._degrees(strengths)
        total = sum(degrees)
        if total <= 0.0:
            return None
        return sum(d * t.xs[0] for d, t in zip(degrees, self.terms)) / total

    def _sampled(self, strengths: tuple[float, ...]) -> float | None:
        """COG, COA (and LM, RM after ACCU BSUM) on the accumulated function's samples."""
        if self.per_conclusion:  # BSUM of clipped terms: every conclusion on its own
            cuts = [(t, strengths[r]) for t, r in self.conclusions if strengths[r] > 0]
        else:
            cuts = [(t, d) for t, d in enumerate([f(strengths) for f in self.degree_of])
                    if d > 0]
        if not cuts:
            return None
        activate = np.minimum if self.act == "MIN" else np.multiply
        term, degree = cuts[0]
        accumulated = activate(self.shapes[term], degree)
        combine = np.maximum if self.accu == "MAX" else np.add
        for term, degree in cuts[1:]:
            combine(accumulated, activate(self.shapes[term], degree), out=accumulated)
        if self.accu == "BSUM":
            np.minimum(accumulated, 1.0, out=accumulated)
        if self.method == "COG":
            area = float(accumulated @ self.area_weights)
            if area <= 0.0:
                return None
            return float(accumulated @ self.moment_weights) / area
        if self.method == "COA":
            return self._bisector(accumulated)
        peak = float(accumulated.max())
        if peak <= 0.0:
            return None
        where = np.flatnonzero(accumulated >= peak - _TIE)
        return float(self.grid[where[0] if self.method == "LM" else where[-1]])

    def _bisector(self, accumulated: np.ndarray) -> float | None:
        """COA: where the area under the accumulated function splits in halves."""
        pieces = (accumulated[:-1] + accumulated[1:]) * (0.5 * self.steps)
        cumulative = np.cumsum(pieces)
        total = float(cumulative[-1])
        if total <= 0.0:
            return None
        half = total / 2.0
        i = int(np.searchsorted(cumulative, half))
        before = float(cumulative[i - 1]) if i > 0 else 0.0
        x0, width = float(self.grid[i]), float(self.steps[i])
        y0, y1 = float(accumulated[i]), float(accumulated[i + 1])
        need = half - before  # area still to cover inside the piece [x0, x0 + width]
        slope = (y1 - y0) / width
        if abs(slope) < 1e-15:
            return x0 + need / y0 if y0 > 0 else x0
        # area(t) = y0 t + slope t^2 / 2 = need, for t in [0, width]
        t = (-y0 + math.sqrt(max(0.0, y0 * y0 + 2.0 * slope * need))) / slope
        return x0 + min(max(t, 0.0), width)

    def _extreme_of_maximum(self, strengths: tuple[float, ...]) -> float | None:
        """LM or RM with ACCU MAX, exactly: the first (last) x where the highest
        activated term reaches the maximum."""
        degrees = self._degrees(strengths)
        if self.act == "MIN":
            tops = [min(d, h) for d, h in zip(degrees, self.heights)]
        else:
            tops = [d * h for d, h in zip(degrees, self.heights)]
        peak = max(tops)
        if peak <= 0.0:
            return None
        found: list[float] = []
        for term, top, degree, height in zip(self.terms, tops, degrees, self.heights):
            if top < peak - _TIE:
                continue
            level = min(peak if self.act == "MIN" else peak / degree, height)
            if self.method == "LM":
                found.append(_first_at_least(term, level, self.low))
            else:
                found.append(-_first_at_least(_mirrored(term), level, -self.high))
        return min(found) if self.method == "LM" else max(found)


def _degree_of(rules: tuple[int, ...], accu: str) -> Callable[[tuple[float, ...]], float]:
    """A term's degree from the rule strengths: the maximum (ACCU MAX) or the sum."""
    if not rules:
        return lambda strengths: 0.0
    if len(rules) == 1:
        return itemgetter(rules[0])
    get = itemgetter(*rules)
    if accu == "MAX":
        return lambda strengths: max(get(strengths))
    return lambda strengths: sum(get(strengths))


def _first_at_least(term: Shape, level: float, low: float) -> float:
    """The smallest x >= low where the term reaches `level` (<= its height)."""
    xs, mus = term.xs, term.mus
    if mus[0] >= level:
        return low
    for i in range(1, len(xs)):
        if mus[i] >= level:
            m0, m1 = mus[i - 1], mus[i]
            return xs[i - 1] + (level - m0) / (m1 - m0) * (xs[i] - xs[i - 1])
    return xs[-1]


def _mirrored(term: Shape) -> Shape:
    return Shape(term.name, tuple(-x for x in reversed(term.xs)), tuple(reversed(term.mus)))


def _grid(output: OutputModel) -> np.ndarray:
    """GRID_POINTS samples over the RANGE plus every breakpoint of the terms (and samples
    across each curve, shapes.py)."""
    points = [np.linspace(output.low, output.high, GRID_POINTS)]
    points += [grid_points(t) for t in output.terms]
    grid = np.unique(np.concatenate(points))
    return grid[(grid >= output.low) & (grid <= output.high)]


def _integral_weights(grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vectors a, b with  a @ mu = integral of mu  and  b @ mu = integral of x mu  for
    any mu that is linear between neighbouring grid points."""
    x0, x1 = grid[:-1], grid[1:]
    h = x1 - x0
    area = np.zeros_like(grid)
    moment = np.zeros_like(grid)
    area[:-1] += h / 2
    area[1:] += h / 2
    moment[:-1] += h * (2 * x0 + x1) / 6
    moment[1:] += h * (x0 + 2 * x1) / 6
    return area, moment
