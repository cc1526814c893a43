"""Our evaluator against scikit-fuzzy on random inputs: every golden and example file.

Two references (exmor.fuzzy.reference): scikit-fuzzy's own ControlSystemSimulation for
the files it can express (ACT : MIN, ACCU : MAX, no singletons), and IEC 61131-7 done
step by step with scikit-fuzzy's helpers for every file. Our answer must lie within 1 % of
the output's range of both, and must fall back to its DEFAULT exactly when the reference
has no answer (no rule gave the output anything).
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from exmor.fuzzy import FuzzyProgram, load_fcl
from exmor.fuzzy.reference import SkfuzzySystem, textbook_outputs
from exmor.language import VARIABLES

from .golden import EXAMPLES, VALID, declared_level

FILES = sorted(VALID.glob("*.fcl")) + sorted(EXAMPLES.glob("*.fcl"))
TOLERANCE = 0.01  # of the output's range
SKFUZZY_POINTS = 501  # scikit-fuzzy's universes: fine enough to be a reference, and quick

_BY_CATEGORY = {
    "ir": st.one_of(st.floats(0, 150), st.just(math.inf)),
    "light": st.floats(0, 1023),
    "raw": st.floats(0, 1023),
    "rho": st.floats(0, 600),
    "angle": st.floats(-180, 180),
    "v": st.floats(-50, 150),
    "phi": st.floats(-150, 150),
}

PROFILE = settings(max_examples=80, deadline=None, database=None,
                   suppress_health_check=[HealthCheck.too_slow])


@lru_cache(maxsize=None)
def program(path: Path) -> FuzzyProgram:
    result = load_fcl(path, level=declared_level(path))
    assert result.program is not None, result.diagnostics
    return result.program


@lru_cache(maxsize=None)
def skfuzzy_system(path: Path) -> SkfuzzySystem | None:
    try:
        return SkfuzzySystem(program(path), points=SKFUZZY_POINTS)
    except ValueError:  # ACT PROD, ACCU BSUM or COGS: scikit-fuzzy cannot say
        return None


def inputs_for(path: Path) -> st.SearchStrategy[dict[str, float]]:
    reads = sorted(program(path).reads)
    return st.fixed_dictionaries({name: _BY_CATEGORY[VARIABLES[name].category]
                                  for name in reads})


def test_scikit_fuzzy_itself_covers_the_files_it_can_express():
    expressible = [p.name for p in FILES if skfuzzy_system(p) is not None]
    assert len(expressible) >= 5, expressible


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_our_outputs_match_scikit_fuzzy_within_one_percent(path):
    ours_program = program(path)
    system = skfuzzy_system(path)
    ranges = {o.name: o.high - o.low for o in ours_program.model.outputs}
    methods = {o.name: o.method for o in ours_program.model.outputs}

    @PROFILE
    @given(inputs_for(path))
    def check(inputs):
        trace = ours_program.evaluate(inputs)
        ours = {"v": trace.v, "phi": trace.phi}
        textbook = textbook_outputs(ours_program, inputs)
        last_bit = textbook_outputs(ours_program, inputs, tie=0.0)
        native = system.outputs(inputs) if system is not None else None
        for name, size in ranges.items():
            allowed = TOLERANCE * max(size, 1.0)
            if textbook[name] is None:
                assert name in trace.defaulted, (name, inputs)
                if native is not None and methods[name] in ("COG", "COA"):
                    assert name not in native  # scikit-fuzzy gives no output at all
                continue  # (for LM and RM scikit-fuzzy answers its range's end anyway)
            assert name not in trace.defaulted, (name, inputs)
            assert abs(ours[name] - textbook[name]) <= allowed, (name, inputs)
            if native is None:
                continue
            if abs(last_bit[name] - textbook[name]) <= allowed:
                assert abs(ours[name] - native[name]) <= allowed, (name, inputs)
            else:  # two maxima equal but for the last bit: scikit-fuzzy picks by that bit
                assert abs(last_bit[name] - native[name]) <= allowed, (name, inputs)

    check()


def test_a_tie_at_the_maximum_is_a_tie_in_the_reference_too():
    """ir4 = 45 gives `near` and `far` both 0.3, but one of them in the last bit less: left
    and straight then peak equally, and LM is the leftmost of the two maxima."""
    path = VALID / "methods_prod_lm_rm.fcl"
    inputs = {"ir1": math.inf, "ir4": 45.0}
    assert program(path).evaluate(inputs).phi == pytest.approx(-40.0)
    assert textbook_outputs(program(path), inputs)["phi"] == pytest.approx(-40.0)
