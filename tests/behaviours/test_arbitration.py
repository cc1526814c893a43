"""Arbitration: avoid overrides, the highest proposing level acts, the map only watches."""

from __future__ import annotations

import pytest

from exmor.behaviours import (ARRIVED, STOP, Arbiter, AvoidLevel, ForwardLevel, Goal,
                              GoalLevel, MapLevel, MotionCommand, Pose, Proposal, build_stack)

from .helpers import RecordingSink, percept, says, silent


def stack(avoid, goal_controller=None, *, sink=None, goal=Goal(500, 0)):
    levels = [AvoidLevel(avoid), ForwardLevel(50.0), MapLevel(sink)]
    if goal_controller is not None:
        levels.append(GoalLevel(goal_controller, goal))
    return Arbiter(levels)


def test_avoid_overrides_every_level_above_it():
    result = stack(says(0, -90, "2", ("0", "1", "2")), says(100, 0)).tick(percept())
    assert result.command == MotionCommand(0, -90)
    assert (result.level, result.fired, result.visited) == ("avoid", "2", ("0", "1", "2"))


def test_the_highest_proposing_level_acts_when_avoid_is_silent():
    result = stack(silent(), says(100, 30, "4", ("0", "3", "4"))).tick(percept())
    assert result.command == MotionCommand(100, 30)
    assert (result.level, result.fired, result.visited) == ("goal", "4", ("0", "3", "4"))


def test_a_silent_goal_controller_lets_the_forward_level_drive():
    result = stack(silent(), silent()).tick(percept())
    assert result.command == MotionCommand(50.0, 0.0)
    assert (result.level, result.fired, result.visited) == ("forward", None, ())


def test_the_passive_map_level_runs_every_tick_but_never_acts():
    sink = RecordingSink()
    arbiter = Arbiter([AvoidLevel(silent()), MapLevel(sink)])
    ticks = [percept(time=t) for t in (0.0, 0.1, 0.2)]
    results = [arbiter.tick(p) for p in ticks]
    assert sink.seen == ticks
    assert all(r.command == STOP and r.level is None for r in results)


def test_the_map_is_fed_even_on_ticks_the_avoid_level_acts():
    sink = RecordingSink()
    stack(says(0, 90), sink=sink).tick(percept(distances={2: 20}))
    assert len(sink.seen) == 1


def test_a_passive_level_that_proposes_is_still_ignored():
    class Chatty:
        name, passive = "chatty", True

        def propose(self, percept):
            return Proposal(MotionCommand(999, 0), "x")

    result = Arbiter([AvoidLevel(silent()), ForwardLevel(20), Chatty()]).tick(percept())
    assert result.level == "forward" and result.command == MotionCommand(20, 0)
    assert result.proposals["chatty"] == Proposal(MotionCommand(999, 0), "x")


def test_every_level_sees_the_same_percept_each_tick():
    avoid, goal = silent(), says(0, 0)
    p = percept(distances={4: 42.0}, goal=Goal(500, 0))
    stack(avoid, goal).tick(p)
    assert avoid.asked[0]["ir4"] == goal.asked[0]["ir4"] == 42.0


def test_arrival_stops_the_robot_and_is_recorded():
    result = stack(silent(), says(100, 0)).tick(percept(pose=Pose(497, 2)))
    assert result.command == STOP
    assert (result.level, result.fired) == ("goal", ARRIVED)


def test_avoid_still_acts_at_the_goal():
    result = stack(says(0, 90, "1"), says(100, 0)).tick(percept(pose=Pose(500, 0)))
    assert result.level == "avoid" and result.command == MotionCommand(0, 90)


def test_nothing_proposing_stops_with_no_level():
    result = Arbiter([AvoidLevel(silent())]).tick(percept())
    assert (result.command, result.level, result.fired, result.visited) == (STOP, None, None, ())
    assert result.proposals == {"avoid": None}


def test_the_result_records_every_level_s_proposal():
    result = stack(silent(), says(100, 30, "4")).tick(percept())
    assert list(result.proposals) == ["avoid", "forward", "map", "goal"]
    assert result.proposals["avoid"] is None and result.proposals["map"] is None
    assert result.proposals["forward"] == Proposal(MotionCommand(50, 0))
    assert result.proposals["goal"].fired == "4"


def test_avoid_only_overrides_when_it_is_the_bottom_level():
    def levels(*order):
        made = {"avoid": AvoidLevel(says(0, 90)), "forward": ForwardLevel(10),
                "goal": GoalLevel(says(1, 2), Goal(900, 0))}
        return Arbiter([made[name] for name in order])

    assert levels("avoid", "forward", "goal").tick(percept()).level == "avoid"
    # a stack whose first level is not avoid: plain "the highest proposing level acts"
    assert levels("forward", "avoid", "goal").tick(percept()).level == "goal"


def test_a_level_may_appear_only_once():
    with pytest.raises(ValueError, match="twice: forward"):
        Arbiter([ForwardLevel(1), ForwardLevel(2)])


def test_a_failing_level_is_named_in_the_error():
    class Broken:
        name, passive = "broken", False

        def propose(self, percept):
            raise ZeroDivisionError("oops")

    with pytest.raises(ZeroDivisionError) as info:
        Arbiter([AvoidLevel(silent()), Broken()]).tick(percept(time=2.5))
    assert "(in level 'broken', at t=2.5 s)" in info.value.__notes__


# -- choosing a level runs it with all levels below it ----------------------------------


def names(levels):
    return [level.name for level in levels]


def test_each_level_comes_with_the_levels_below_it():
    common = dict(avoid=silent(), forward_speed=40.0)
    assert names(build_stack("avoid", **common)) == ["avoid"]
    assert names(build_stack("forward", **common)) == ["avoid", "forward"]
    assert names(build_stack("map", **common)) == ["avoid", "forward", "map"]
    goal = dict(goal_controller=silent(), goal=Goal(100, 0))
    assert names(build_stack("goal", **common, **goal)) == ["avoid", "forward", "goal"]
    assert names(build_stack("goal", **common, **goal, mapping=True)) == [
        "avoid", "forward", "map", "goal"]


def test_the_stack_carries_the_settings():
    sink = RecordingSink()
    levels = build_stack("goal", avoid=silent(), forward_speed=33.0, goal_controller=silent(),
                         goal=Goal(10, 20, 30), map_sink=sink, mapping=True,
                         distance_tolerance=3.0, heading_tolerance=7.0)
    forward, map_level, goal = levels[1], levels[2], levels[3]
    assert forward.speed == 33.0 and map_level.sink is sink
    assert goal.goal == Goal(10, 20, 30)
    assert (goal.distance_tolerance, goal.heading_tolerance) == (3.0, 7.0)


def test_the_goal_level_needs_a_goal_and_a_controller():
    with pytest.raises(ValueError, match="needs a goal controller and a goal"):
        build_stack("goal", avoid=silent(), forward_speed=1.0)
    with pytest.raises(ValueError, match="needs a goal$"):
        build_stack("goal", avoid=silent(), forward_speed=1.0, goal_controller=silent())


def test_explore_stacks_every_level_below_it_and_unknown_levels_are_named():
    stack = build_stack("explore", avoid=silent(), forward_speed=40.0,
                        goal_controller=silent(), map_sink=RecordingSink())
    assert [level.name for level in stack] == ["avoid", "forward", "map", "goal", "explore"]
    assert stack[-1].goal_level is stack[3]  # the exploration steers the goal level
    with pytest.raises(ValueError, match="unknown level 'fly'; the levels are avoid, forward"):
        build_stack("fly", avoid=silent(), forward_speed=1.0)


def test_mapping_runs_with_any_level_from_forward_up():
    sink = RecordingSink()
    forward = build_stack("forward", avoid=silent(), forward_speed=40.0, map_sink=sink,
                          mapping=True)
    assert [level.name for level in forward] == ["avoid", "forward", "map"]
    Arbiter(forward).tick(percept())
    assert len(sink.seen) == 1
    plain = build_stack("forward", avoid=silent(), forward_speed=40.0)
    assert [level.name for level in plain] == ["avoid", "forward"]
