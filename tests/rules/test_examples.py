"""The example rule files: each checks clean for the level it declares, and behaves sensibly
on hand-made percepts (they run on the twin in a later step)."""

from __future__ import annotations

import math

import pytest

from exmor.language import LEVELS_WITH_GOAL
from exmor.rules import load_rules

from .golden import EXAMPLES, declared_level

FILES = sorted(EXAMPLES.glob("*.rules"))
CLEAR = {f"ir{i}": math.inf for i in range(8)} | {"v": 0.0, "phi": 0.0}


def example(name: str):
    path = EXAMPLES / name
    result = load_rules(path, level=declared_level(path))
    assert result.program is not None
    return result.program


def seeing(**distances: float) -> dict[str, float]:
    return CLEAR | distances


def goal(rho: float, alpha: float, beta: float = 0.0) -> dict[str, float]:
    return CLEAR | {"rho": rho, "alpha": alpha, "beta": beta}


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_example_declares_its_level_and_checks_clean(path):
    level = declared_level(path)
    assert level in LEVELS_WITH_GOAL, f"{path.name} needs a `// level: NAME` header line"
    assert path.read_text(encoding="utf-8").startswith("//"), "start with what it does"
    result = load_rules(path, level=level)
    assert result.diagnostics == ()


def test_the_papers_figures_are_there_verbatim():
    texts = {p.name: p.read_text(encoding="utf-8") for p in FILES}
    assert "0:  ir0<far, ir1<far;  v=0, phi=l_slow;  #1\n" in texts["fig6_syntax.rules"]
    assert ("0: alpha>pos_small; v=0, phi=r_fast; #1\n"
            "1: alpha<neg_small; v=0, phi=l_fast; v=fast, phi=0\n") in texts[
        "fig7a_turn_then_go.rules"]
    assert "3: alpha>pos_small; v=slow, phi=r_fast; #4\n" in texts[
        "fig8a_move_while_turning.rules"]


def test_figure_7a_turns_towards_the_goal_then_goes():
    p = example("fig7a_turn_then_go.rules")
    assert p.evaluate(goal(500, 30))[:2] == (0, 90)  # goal to the right: turn right
    assert p.evaluate(goal(500, -30))[:2] == (0, -90)
    assert p.evaluate(goal(500, 1))[:2] == (100, 0)


def test_avoid_is_silent_when_nothing_is_near_so_the_level_below_acts():
    p = example("avoid.rules")
    assert p.evaluate(CLEAR).silent
    assert p.evaluate(seeing(ir0=55, ir5=55, ir6=5, ir7=5)).silent  # walls at a distance, behind


@pytest.mark.parametrize(("seen", "turn"), [
    ({"ir1": 40}, "right"), ({"ir2": 40}, "right"), ({"ir0": 20}, "right"),
    ({"ir4": 55}, "left"), ({"ir3": 40}, "left"), ({"ir5": 20}, "left"),
    ({"ir2": 30, "ir3": 30, "ir0": 40}, "right"), ({"ir2": 30, "ir3": 30, "ir5": 40}, "left"),
])
def test_avoid_turns_away_from_what_it_sees(seen, turn):
    d = example("avoid.rules").evaluate(seeing(**seen))
    assert not d.silent
    assert (d.phi > 0) == (turn == "right") and d.phi != 0


def test_avoid_never_drives_forward_into_an_obstacle_straight_ahead():
    d = example("avoid.rules").evaluate(seeing(ir2=20, ir3=20))
    assert d.v == 0 and d.phi != 0


@pytest.mark.parametrize(("side", "wall", "front", "towards", "away"), [
    ("left", "ir0", "ir2", -1, 1), ("right", "ir5", "ir3", 1, -1)])
def test_wall_following_keeps_the_band(side, wall, front, towards, away):
    p = example(f"wall_follow_{side}.rules")
    in_band, too_near, too_far = (p.evaluate(seeing(**{wall: d})) for d in (40, 20, 55))
    assert in_band[:2] == (100, 0)
    assert math.copysign(1, too_near.phi) == away and too_near.v > 0
    assert math.copysign(1, too_far.phi) == towards and too_far.v > 0
    lost = p.evaluate(CLEAR)
    assert math.copysign(1, lost.phi) == towards and lost.v > 0
    corner = p.evaluate(seeing(**{wall: 40, front: 30}))
    assert corner.v == 0 and math.copysign(1, corner.phi) == away


def test_smooth_goal_approach_curves_far_away_and_turns_on_the_spot_near():
    p = example("goal_smooth.rules")
    far_right = p.evaluate(goal(400, 20))
    assert far_right.v == 100 and far_right.phi > 0
    assert p.evaluate(goal(400, 90))[:2] == (0, 90)
    assert p.evaluate(goal(400, -2))[:2] == (100, 0)
    near_left = p.evaluate(goal(60, -20))
    assert near_left.v == 0 and near_left.phi < 0
    assert p.evaluate(goal(60, 0))[:2] == (40, 0)


def test_smooth_goal_approach_turns_to_the_goal_heading_then_stops():
    p = example("goal_smooth.rules")
    assert p.evaluate(goal(5, alpha=120, beta=40))[:2] == (0, 30)
    assert p.evaluate(goal(5, alpha=0, beta=-40))[:2] == (0, -30)
    done = p.evaluate(goal(5, alpha=70, beta=2))
    assert done[:2] == (0, 0) and not done.silent and done.visited == (0, 20, 21)
