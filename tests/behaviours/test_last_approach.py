"""The goal level's last approach: a wall beyond the goal does not keep the robot from it,
anything on the way does."""

from __future__ import annotations

import math

from exmor.behaviours.arbitration import Arbiter
from exmor.behaviours.command import MotionCommand
from exmor.behaviours.last_approach import LAST_APPROACH_MM, passes_avoid, way_is_clear
from exmor.behaviours.levels import Proposal

NOTHING = (math.inf,) * 8


def ahead(distance: float) -> tuple[float, ...]:
    """Both front sensors (2 and 3) see a wall `distance` mm away."""
    return (math.inf, math.inf, distance, distance, math.inf, math.inf, math.inf, math.inf)


def test_a_wall_beyond_the_goal_leaves_the_way_clear():
    assert way_is_clear(ahead(40.0), rho=20.0, alpha=0.0)


def test_a_wall_before_the_goal_blocks_the_way():
    assert not way_is_clear(ahead(40.0), rho=80.0, alpha=0.0)


def test_a_wall_beside_the_way_blocks_it_only_when_the_body_would_touch_it():
    side = (5.0,) + (math.inf,) * 7  # sensor 0, at the left, 90 degrees
    assert not way_is_clear(side, rho=60.0, alpha=0.0)  # 28 mm from the centre line
    far_side = (40.0,) + (math.inf,) * 7
    assert way_is_clear(far_side, rho=60.0, alpha=0.0)


def test_the_goal_to_the_right_is_judged_in_its_own_direction():
    # a wall ahead 20 mm away does not block a goal 50 mm to the right
    right_goal = (math.inf, math.inf, 20.0, math.inf, math.inf, math.inf, math.inf, math.inf)
    assert way_is_clear(right_goal, rho=50.0, alpha=90.0)
    assert not way_is_clear(right_goal, rho=50.0, alpha=0.0)


def test_only_near_the_goal():
    assert passes_avoid(NOTHING, rho=LAST_APPROACH_MM - 1, alpha=0.0)
    assert not passes_avoid(NOTHING, rho=LAST_APPROACH_MM + 1, alpha=0.0)


class _Level:
    passive = False

    def __init__(self, name: str, proposal: Proposal | None) -> None:
        self.name = name
        self._proposal = proposal

    def propose(self, percept):
        return self._proposal


def _acting(goal: Proposal) -> str | None:
    avoid = Proposal(MotionCommand(0.0, 90.0), fired="2")
    return Arbiter([_Level("avoid", avoid), _Level("goal", goal)]).tick(None).level


def test_the_arbiter_lets_a_last_approach_pass_the_avoid_level_and_nothing_else():
    command = MotionCommand(40.0, 0.0)
    assert _acting(Proposal(command, fired="11", over_avoid=True)) == "goal"
    assert _acting(Proposal(command, fired="11")) == "avoid"
