"""The pieces together on a drive made of whole encoder pulses: the signs of alpha, phi, the
wheel speeds and odometry must agree, or the paper's goal programs never reach their goal."""

from __future__ import annotations

import math

import pytest

from exmor.behaviours import (ARRIVED, STOP, Arbiter, DecisionTreeController, Goal, Odometry,
                              Percept, build_stack, wheel_speeds)
from exmor.body import KHEPERA_I

from .helpers import RULES, silent

B = KHEPERA_I.wheel_base
TICKS_PER_CONTROL = 5  # 10 ms motor ticks per 50 ms control tick


def drive_to(goal: Goal, rules: str, *, limit: int = 20, max_ticks: int = 2000):
    """Run the goal stack until it reports arrival; the wheels add exactly their speed
    (pulses per 10 ms) to the counters every 10 ms, as an ideal Khepera would."""
    controller = DecisionTreeController.from_file(RULES / rules, level="goal")
    arbiter = Arbiter(build_stack("goal", avoid=silent(), forward_speed=50.0,
                                  goal_controller=controller, goal=goal))
    odometry = Odometry(B)
    counts, command, levels = (0, 0), STOP, []
    for tick in range(max_ticks):
        pose = odometry.update(counts)
        percept = Percept(tick * 0.05, (0,) * 8, (450,) * 8, (math.inf,) * 8, pose, command)
        result = arbiter.tick(percept)
        levels.append(result.level)
        if result.fired == ARRIVED:
            return pose, tick, levels
        left, right = wheel_speeds(result.command, B, limit)
        counts = (counts[0] + TICKS_PER_CONTROL * left, counts[1] + TICKS_PER_CONTROL * right)
        command = result.command
    raise AssertionError(f"no arrival after {max_ticks} ticks; at {pose}")


@pytest.mark.parametrize("rules", ["fig7a_turn_then_go.rules",
                                   "fig8a_move_while_turning.rules"])
@pytest.mark.parametrize("goal", [Goal(300, -200), Goal(300, 200), Goal(-200, 50)])
def test_the_paper_s_goal_programs_reach_goals_on_either_side(rules, goal):
    pose, _, levels = drive_to(goal, rules)
    assert math.hypot(goal.x - pose.x, goal.y - pose.y) <= 10.0
    assert set(levels) == {"goal"}


def test_moving_while_turning_is_faster_as_the_paper_found():
    goal = Goal(400, -300)
    _, ticks_7a, _ = drive_to(goal, "fig7a_turn_then_go.rules")
    _, ticks_8a, _ = drive_to(goal, "fig8a_move_while_turning.rules")
    assert ticks_8a < ticks_7a


@pytest.mark.parametrize("heading", [90.0, -135.0, 180.0])
def test_goal_smooth_also_reaches_the_goal_heading(heading):
    goal = Goal(250, -150, heading)
    pose, _, _ = drive_to(goal, "goal_smooth.rules")
    assert math.hypot(goal.x - pose.x, goal.y - pose.y) <= 10.0
    off = math.remainder(math.degrees(pose.heading) - heading, 360.0)
    assert abs(off) <= 5.0
