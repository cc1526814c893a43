"""Decision-tree controllers from the paper's examples, on hand-made percepts."""

from __future__ import annotations

import pytest

from exmor.behaviours import (ControlOutput, Controller, DecisionTreeController, Goal,
                              MotionCommand, Pose, wheel_speeds)
from exmor.language import DEFAULT_NAMES, RulesError
from exmor.rules import ProgramSlot

from .helpers import RULES, percept


def controller(file: str, level: str) -> DecisionTreeController:
    return DecisionTreeController.from_file(RULES / file, level=level)


def goal_inputs(goal: Goal, pose: Pose = Pose()) -> dict[str, float]:
    return percept(goal=goal, pose=pose).inputs()


def test_fig7a_turns_right_on_the_spot_towards_a_goal_on_the_right():
    fig7a = controller("fig7a_turn_then_go.rules", "goal")
    out = fig7a.decide(goal_inputs(Goal(100, -200)))  # y left, so the goal is to the right
    assert out == ControlOutput(MotionCommand(0.0, 90.0), "0", ("0",))
    left, right = wheel_speeds(out.command, 53.0, 127)
    assert left > 0 > right  # turning right: the right wheel is the slower


def test_fig7a_turns_left_towards_a_goal_on_the_left_and_goes_when_facing_it():
    fig7a = controller("fig7a_turn_then_go.rules", "goal")
    assert fig7a.decide(goal_inputs(Goal(100, 200))) == ControlOutput(
        MotionCommand(0.0, -90.0), "1", ("0", "1"))
    assert fig7a.decide(goal_inputs(Goal(300, 5))) == ControlOutput(
        MotionCommand(100.0, 0.0), "1", ("0", "1"))


def test_fig7a_knows_its_file_and_size():
    fig7a = controller("fig7a_turn_then_go.rules", "goal")
    assert fig7a.name == "fig7a_turn_then_go.rules"
    assert fig7a.rule_count == 2 and fig7a.reads == {"alpha"}
    assert isinstance(fig7a, Controller)


def test_fig8a_moves_while_turning_far_from_the_goal_and_not_near_it():
    fig8a = controller("fig8a_move_while_turning.rules", "goal")
    far_right = fig8a.decide(goal_inputs(Goal(300, -300)))
    assert far_right.command == MotionCommand(40.0, 90.0) and far_right.visited == ("0", "3")
    near_right = fig8a.decide(goal_inputs(Goal(50, -50)))
    assert near_right.command == MotionCommand(0.0, 90.0)
    assert near_right.visited == ("0", "1") and near_right.fired == "1"
    far_left = fig8a.decide(goal_inputs(Goal(300, 300)))
    assert far_left.command == MotionCommand(40.0, -90.0) and far_left.fired == "4"


def test_goal_smooth_curves_far_away_and_turns_to_the_goal_heading_at_the_goal():
    smooth = controller("goal_smooth.rules", "goal")
    curving = smooth.decide(goal_inputs(Goal(1000, -100)))  # about 6 deg to the right
    assert curving.command == MotionCommand(100.0, 30.0)
    at_goal_facing_wrong = smooth.decide(goal_inputs(Goal(2, 0, 90)))  # turn left 90
    assert at_goal_facing_wrong.command == MotionCommand(0.0, -30.0)
    assert at_goal_facing_wrong.visited == ("0", "20", "21")
    done = smooth.decide(goal_inputs(Goal(2, 0, 90), Pose(0, 0, 1.5708)))
    assert done.command == MotionCommand(0.0, 0.0) and done.fired == "21"


def test_avoid_is_silent_when_nothing_is_near_and_turns_away_from_obstacles():
    avoid = controller("avoid.rules", "avoid")
    assert avoid.decide(percept().inputs()) is None
    ahead_left = avoid.decide(percept(distances={2: 40}).inputs())
    assert ahead_left.command == MotionCommand(0.0, 90.0) and ahead_left.fired == "12"
    ahead_right = avoid.decide(percept(distances={3: 40}).inputs())
    assert ahead_right.command == MotionCommand(0.0, -90.0) and ahead_right.fired == "17"
    cornered = avoid.decide(percept(distances={2: 30, 3: 30, 5: 20}).inputs())
    assert cornered.command == MotionCommand(0.0, -90.0)  # ahead and on the right: turn left
    assert cornered.visited == ("0", "10", "11", "12")
    # a turn already begun goes on, so that a corner cannot make it dither
    turning = percept(distances={2: 30, 3: 30, 5: 20}, command=MotionCommand(0.0, 90.0))
    assert avoid.decide(turning.inputs()).command == MotionCommand(0.0, 90.0)


def test_swapping_the_program_changes_the_output_at_the_next_tick():
    slot = ProgramSlot(level="avoid")
    rules = DecisionTreeController(slot, name="live")
    inputs = percept(distances={0: 20}).inputs()
    assert rules.decide(inputs) is None and rules.rule_count == 0 and rules.reads == set()
    slot.replace("0: ir0<close; v=0, phi=r_fast")
    assert rules.decide(inputs).command == MotionCommand(0.0, 90.0)
    slot.replace("0: ir0<near; v=slow, phi=l_slow; v=fast")
    assert rules.decide(inputs).command == MotionCommand(40.0, -30.0)
    assert rules.reads == {"ir0"}


def test_new_named_values_change_the_output_at_the_next_tick():
    rules = controller("fig7a_turn_then_go.rules", "goal")
    inputs = goal_inputs(Goal(100, -8))  # about 4.6 deg to the right: within pos_small
    assert rules.decide(inputs).command == MotionCommand(100.0, 0.0)
    rules.slot.set_names(DEFAULT_NAMES.with_value("angle", "pos_small", 2))
    assert rules.decide(inputs).command == MotionCommand(0.0, 90.0)


def test_a_file_with_errors_raises_with_its_diagnostics(tmp_path):
    bad = tmp_path / "bad.rules"
    bad.write_text("0: ir0=>far; v=0\n1: rho<near; v=0\n", encoding="utf-8")
    with pytest.raises(RulesError) as info:
        DecisionTreeController.from_file(bad, level="avoid")
    codes = [d.code for d in info.value.diagnostics]
    assert "unknown-operator" in codes and "goal-variable" in codes
    assert "bad.rules:1:" in str(info.value)


def test_a_missing_file_raises_too(tmp_path):
    with pytest.raises(RulesError, match="cannot read the file"):
        DecisionTreeController.from_file(tmp_path / "nowhere.rules", level="goal")


def test_warnings_are_kept(tmp_path):
    path = tmp_path / "warn.rules"
    path.write_text("0: ir0<far; v=0; v=1\n5: ir0<far; v=2\n", encoding="utf-8")
    rules = DecisionTreeController.from_file(path, level="avoid")
    assert [d.code for d in rules.diagnostics] == ["unreachable"]


def test_the_slot_keeps_the_level_so_goal_rules_cannot_enter_an_avoid_controller():
    avoid = controller("avoid.rules", "avoid")
    problems = avoid.slot.replace("0: rho<near; v=0")
    assert [d.code for d in problems] == ["goal-variable"]
    assert avoid.rule_count == 13
