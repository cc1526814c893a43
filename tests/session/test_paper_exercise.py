"""The paper's exercise (section 4) as `exmor compare` runs it by default: Figure 7a (turn
on the spot, then go) against Figure 8a (already move while turning), on the default goals
in the default arena, with the twin's noise on and fixed seeds.

The paper measured 8 s for 7a and 6.5 s for 8a on one goal (8a/7a = 0.81). With the shipped
named values the twin gives 7a about 6 s on a typical default goal, and 8a wins by about
3 %: docs/rules.md ("The named values, and the paper's exercise") says why the kinematics
of these two rule sets cannot give much more than 10 % on any goal.
"""

from __future__ import annotations

import statistics
from pathlib import Path

from exmor.behaviours.percept import Goal
from exmor.commands.compare import DEFAULT_GOALS
from exmor.session.compare_ranking import rank
from exmor.session.compare_trials import Trial, run_trials
from exmor.session.experiment import Experiment
from tests.conftest import ROOT

RULES = ROOT / "examples" / "rules"
FIG7A = RULES / "fig7a_turn_then_go.rules"
FIG8A = RULES / "fig8a_move_while_turning.rules"
PAPER_7A_S = 8.0


def exercise(seeds: range):
    trials = [Trial(f, Goal.parse(g), s) for f in (FIG7A, FIG8A) for g in DEFAULT_GOALS
              for s in seeds]
    return run_trials(trials, Experiment(level="goal", max_time=60.0), jobs=1)


def test_figure_8a_beats_7a_on_the_default_goals_with_noise_on():
    results = exercise(range(3))
    assert all(r.reached and r.collisions == 0 for r in results)
    table = {Path(t.file).name: t for t in rank(results)}
    t7 = table[FIG7A.name].mean_time
    t8 = table[FIG8A.name].mean_time
    assert list(table)[0] == FIG8A.name  # ranked first
    assert t8 / t7 < 0.98, (t7, t8)


def test_figure_7a_needs_about_the_papers_time_on_a_typical_default_goal():
    results = [r for r in exercise(range(1)) if r.file == str(FIG7A)]
    typical = statistics.median(r.time for r in results)
    assert PAPER_7A_S / 1.5 <= typical <= PAPER_7A_S * 1.5, typical
