"""A text compiled the same way is compiled once per process: what `exmor compare` saves
on every trial after the first, without a result ever standing for another text."""

from __future__ import annotations

from exmor.behaviours.percept import Goal
from exmor.fuzzy import compile_fcl
from exmor.language import DEFAULT_NAMES, NamedValues
from exmor.rules import compile_rules
from exmor.session.compare_exercise import EXERCISES
from exmor.session.compare_trials import Trial, run_trials
from exmor.session.experiment import Experiment
from tests.conftest import ROOT

TEXT = "0: ir2<far; v=0, phi=r_fast; v=fast, phi=0\n"


def test_the_same_text_gives_the_same_result_and_any_difference_a_new_one():
    first = compile_rules(TEXT, "a.rules", level="avoid")
    assert compile_rules(TEXT, "a.rules", level="avoid") is first
    assert compile_rules(TEXT, "b.rules", level="avoid") is not first  # named by its file
    assert compile_rules(TEXT, "a.rules", level="goal") is not first
    other = NamedValues({"ir": {"far": 40.0}, "v": {"fast": 80.0}, "phi": {"r_fast": 90.0}})
    rebound = compile_rules(TEXT, "a.rules", level="avoid", names=other)
    assert rebound is not first and rebound.program.names == other
    assert compile_rules(TEXT + "// more\n", "a.rules", level="avoid") is not first
    assert compile_rules(TEXT, "a.rules", available={"ir2", "v", "phi"}) is \
        compile_rules(TEXT, "a.rules", available=["phi", "v", "ir2"])  # a set of names


def test_a_text_with_errors_is_kept_with_its_errors():
    bad = compile_rules("0: ir9<far; v=0\n", "bad.rules", level="avoid")
    again = compile_rules("0: ir9<far; v=0\n", "bad.rules", level="avoid")
    assert again is bad and not bad.ok and bad.diagnostics


def test_fuzzy_controllers_are_kept_too():
    text = (ROOT / "examples" / "fuzzy" / "avoid.fcl").read_text()
    first = compile_fcl(text, "avoid.fcl", level="avoid", names=DEFAULT_NAMES)
    assert compile_fcl(text, "avoid.fcl", level="avoid", names=DEFAULT_NAMES) is first


def test_a_class_of_trials_compiles_each_file_once():
    compile_rules.cache_clear()
    files = [ROOT / "examples" / "rules" / name
             for name in ("fig7a_turn_then_go.rules", "fig8a_move_while_turning.rules")]
    trials = [Trial(f, Goal(200.0, 0.0), seed) for f in files for seed in range(3)]
    base = Experiment(level="goal", max_time=10.0)
    results = run_trials(trials, base, jobs=1, exercise=EXERCISES["goal"])
    assert all(r.reached for r in results)
    # the two students' files, the shipped avoid rules and the escape's wall follower
    assert compile_rules.cache_info().misses == 4
    assert compile_rules.cache_info().hits == 3 * len(trials) - 4  # 3 files a trial
