"""Each level on its own: what it proposes for a hand-made percept."""

from __future__ import annotations

import math

import pytest

from exmor.behaviours import (ARRIVED, STOP, AvoidLevel, ForwardLevel, Goal, GoalLevel,
                              Level, MapLevel, MotionCommand, Pose, Proposal)

from .helpers import RecordingSink, percept, says, silent


def test_the_avoid_level_passes_the_controller_output_on():
    level = AvoidLevel(says(0, 90, "2", ("0", "1", "2")))
    assert level.propose(percept(distances={3: 20})) == Proposal(
        MotionCommand(0, 90), "2", ("0", "1", "2"))
    assert AvoidLevel(silent()).propose(percept()) is None


def test_the_avoid_level_gives_its_controller_the_rule_inputs():
    controller = silent()
    AvoidLevel(controller).propose(percept(distances={1: 33.0}))
    assert controller.asked[0]["ir1"] == 33.0 and "rho" not in controller.asked[0]


def test_the_forward_level_always_drives_straight_at_its_speed():
    level = ForwardLevel(60.0)
    for p in (percept(), percept(distances={2: 10}), percept(pose=Pose(5, 5, 1))):
        assert level.propose(p) == Proposal(MotionCommand(60.0, 0.0))


def test_a_forward_controller_drives_and_the_straight_drive_fills_its_silences():
    assert ForwardLevel(60, controller=says(40, -30, "6")).propose(percept()).command == \
        MotionCommand(40, -30)
    assert ForwardLevel(60, controller=silent()).propose(percept()).command == \
        MotionCommand(60, 0)


def test_the_forward_speed_must_be_finite():
    with pytest.raises(ValueError, match="forward speed"):
        ForwardLevel(math.nan)


def test_the_map_level_feeds_its_sink_and_never_commands():
    sink = RecordingSink()
    level = MapLevel(sink)
    assert level.passive
    p = percept(time=1.5)
    assert level.propose(p) is None
    assert sink.seen == [p]
    level.enabled = False
    assert level.propose(percept()) is None and len(sink.seen) == 1
    assert MapLevel().propose(p) is None and not MapLevel().mapping


def test_the_goal_level_asks_its_controller_with_its_goal():
    controller = says(0, 90)
    level = GoalLevel(controller, Goal(0, -300))
    proposal = level.propose(percept())  # the percept has no goal; the level adds its own
    assert proposal == Proposal(MotionCommand(0, 90), "0", ("0",))
    asked = controller.asked[0]
    assert asked["rho"] == pytest.approx(300) and asked["alpha"] == pytest.approx(90)


def test_the_goal_can_change_between_ticks():
    controller = says(0, 90)
    level = GoalLevel(controller, Goal(0, -300))
    level.propose(percept())
    level.goal = Goal(0, 300)
    level.propose(percept())
    assert [a["alpha"] for a in controller.asked] == [pytest.approx(90), pytest.approx(-90)]


def test_a_silent_goal_controller_leaves_the_goal_level_silent():
    assert GoalLevel(silent(), Goal(500, 0)).propose(percept()) is None


@pytest.mark.parametrize("pose, goal, arrived", [
    (Pose(95, 0), Goal(100, 0), True),  # 5 mm off, no heading wanted
    (Pose(89, 0), Goal(100, 0), False),  # 11 mm off
    (Pose(100, 0, 0.0), Goal(100, 0, 3), True),  # 3 deg off the goal heading
    (Pose(100, 0, 0.0), Goal(100, 0, 30), False),  # 30 deg off it
    (Pose(100, 0, math.radians(179)), Goal(100, 0, -179), True),  # 2 deg, across +-180
])
def test_arrival_needs_the_position_and_the_heading(pose, goal, arrived):
    level = GoalLevel(says(100, 0), goal)
    assert level.arrived(percept(pose=pose)) is arrived
    proposal = level.propose(percept(pose=pose))
    if arrived:
        assert proposal == Proposal(STOP, fired=ARRIVED)
    else:
        assert proposal.command == MotionCommand(100, 0)


def test_tolerances_are_settings():
    level = GoalLevel(says(100, 0), Goal(100, 0, 30), distance_tolerance=1.0,
                      heading_tolerance=45.0)
    assert level.arrived(percept(pose=Pose(99.5, 0)))
    assert not level.arrived(percept(pose=Pose(98, 0)))
    with pytest.raises(ValueError, match="distance tolerance"):
        GoalLevel(says(0, 0), Goal(0, 0), distance_tolerance=-1)


def test_the_built_in_levels_are_levels_with_their_names():
    levels = [AvoidLevel(silent()), ForwardLevel(10), MapLevel(), GoalLevel(silent(), Goal(1, 1))]
    assert all(isinstance(level, Level) for level in levels)
    assert [level.name for level in levels] == ["avoid", "forward", "map", "goal"]
    assert [level.passive for level in levels] == [False, False, True, False]
