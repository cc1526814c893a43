"""A wall follower that circles beside a wall it never reaches turns that wall onto its
left (`LoopFollower`, REACQUIRE_AFTER_DEG): a circle that turns left has the walls outside
it on the robot's right, where the left-hand follower never looks for them."""

from __future__ import annotations

import math

from exmor.behaviours import Pose
from exmor.behaviours.explore.following import (REACQUIRE_AFTER_DEG, REACQUIRE_LIMIT_S,
                                                LoopFollower)
from tests.behaviours.helpers import percept, says

TURN = "wall on the right: turn it onto the left"
CURVE_LEFT = says(40, -30, fired="6")  # the shipped follower's search: curve left


def circle(follower: LoopFollower, degrees: float, start: float = 0.0,
           seen: dict[int, float] | None = None, t0: float = 0.0) -> list[str]:
    """Drive the follower round a circle of 76 mm radius, a degree a tick (anticlockwise),
    with `seen` in sight; the rules each tick fired."""
    fired = []
    for k in range(int(degrees)):
        a = math.radians(start + k)
        pose = Pose(76.0 * math.sin(a), 76.0 - 76.0 * math.cos(a), a)
        fired.append(follower.propose(percept(pose=pose, distances=seen,
                                              time=t0 + 0.03 * k)).fired)
    return fired


def test_after_a_full_circle_with_a_wall_on_the_right_it_turns_left_on_the_spot():
    follower = LoopFollower(CURVE_LEFT)
    assert set(circle(follower, REACQUIRE_AFTER_DEG - 5, seen={5: 45.0})) == {"6"}
    fired = circle(follower, 10, start=REACQUIRE_AFTER_DEG - 5, seen={5: 45.0}, t0=20.0)
    assert fired[-1] == TURN
    pose = Pose(0.0, 0.0, math.radians(REACQUIRE_AFTER_DEG + 5))
    proposal = follower.propose(percept(pose=pose, distances={5: 45.0}, time=20.4))
    assert proposal.fired == TURN
    assert proposal.command.v == 0.0 and proposal.command.phi < 0  # on the spot, left
    # the wall comes onto the left: the follower drives again
    assert follower.propose(percept(pose=pose, distances={0: 45.0}, time=21.0)).fired == "6"


def test_no_turn_without_a_wall_on_the_right_or_before_a_full_circle():
    follower = LoopFollower(CURVE_LEFT)
    assert set(circle(follower, 2 * REACQUIRE_AFTER_DEG)) == {"6"}  # free space: curve on
    follower = LoopFollower(CURVE_LEFT)
    assert set(circle(follower, REACQUIRE_AFTER_DEG - 20, seen={5: 45.0})) == {"6"}


def test_a_wall_on_the_left_on_the_way_starts_the_count_again():
    follower = LoopFollower(CURVE_LEFT)
    circle(follower, 300, seen={5: 45.0})
    circle(follower, 1, start=300, seen={0: 50.0})  # the follower is steered by a wall
    assert set(circle(follower, 300, start=301, seen={5: 45.0}, t0=10.0)) == {"6"}
    farther = LoopFollower(CURVE_LEFT)  # seen farther off than the follower steers by
    circle(farther, 300, seen={5: 45.0})
    circle(farther, 1, start=300, seen={1: 70.0})
    assert TURN in circle(farther, 100, start=301, seen={5: 45.0}, t0=10.0)


def test_a_turn_that_finds_nothing_ends_and_the_follower_circles_on():
    follower = LoopFollower(CURVE_LEFT)
    circle(follower, REACQUIRE_AFTER_DEG + 5, seen={5: 45.0})
    pose = Pose(0.0, 0.0, 0.0)
    assert follower.propose(percept(pose=pose, distances={5: 45.0}, time=15.0)).fired == TURN
    late = 15.0 + REACQUIRE_LIMIT_S + 0.1
    assert follower.propose(percept(pose=pose, time=late)).fired == "6"
