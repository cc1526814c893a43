"""The goal exercise's arena: open, the robot in the middle, every default goal on a clear
straight line; and goals the twin knows cannot be reached are refused before the run."""

from __future__ import annotations

import io
import math
from types import SimpleNamespace

import numpy as np
import pytest

from exmor.behaviours.percept import Goal
from exmor.body import KHEPERA_I
from exmor.geometry import from_frame
from exmor.commands.compare import DEFAULT_GOALS, compare_command
from exmor.session.experiment import (Experiment, GoalRefused, build_session, goal_problem,
                                      twin_goal_problem)
from exmor.session.link import builtin_world
from exmor.session.records import Outcome
from exmor.commands.run import EXIT_BAD_INPUT, run_command
from tests.conftest import ROOT, WORLDS, twin_on_pty

RULES = ROOT / "examples" / "rules"
WALL_MARGIN_MM = 100.0


def test_the_open_arena_starts_the_robot_far_from_every_wall():
    world = builtin_world("goal")
    x, y, _ = world.start
    clearance, _ = world.geometry.clearance(x, y)
    assert clearance[0] >= 500  # the box started it 32 mm from a wall


@pytest.mark.parametrize("text", DEFAULT_GOALS)
def test_every_default_goal_lies_on_a_straight_line_clear_of_the_walls(text):
    """Every point of the straight path keeps the robot's body 100 mm from every wall."""
    world = builtin_world("goal")
    goal = Goal.parse(text)
    fractions = np.linspace(0.0, 1.0, 2001)
    xs, ys = from_frame(goal.x * fractions, goal.y * fractions, world.start_pose)
    clearance, _ = world.geometry.clearance(xs, ys)
    assert clearance.min() - KHEPERA_I.radius > WALL_MARGIN_MM, (text, clearance.min())
    assert 400 <= math.hypot(goal.x, goal.y) <= 500  # far enough for the turn to matter


def test_goal_runs_default_to_the_open_arena_and_other_levels_to_the_box():
    for level, goal, name in (("goal", Goal(0, -450), "open arena"),
                              ("forward", None, "empty box")):
        session = build_session(Experiment(level=level, goal=goal, ideal=True))
        try:
            assert session.link.world.name == name
        finally:
            session.close()
    assert Experiment(level="goal").settings()["world"] == "<built-in open arena>"


def test_a_default_goal_is_reached_without_touching_anything():
    session = build_session(Experiment(level="goal", goal=Goal.parse(DEFAULT_GOALS[0]),
                                       goal_file=RULES / "fig7a_turn_then_go.rules"))
    try:
        result = session.run()
    finally:
        session.close()
    assert result.outcome is Outcome.GOAL_REACHED
    assert result.collisions == 0


def test_from_frame_turns_with_the_start_heading():
    # facing +y: ahead is +y, left is -x
    x, y = from_frame(100.0, 50.0, (700.0, 700.0, math.pi / 2))
    assert (x, y) == (pytest.approx(650.0), pytest.approx(800.0))


def test_a_goal_outside_the_arena_is_refused_with_where_it_would_be():
    world = builtin_world("goal")
    problem = goal_problem(world, world.start_pose, Goal(2000, 0), KHEPERA_I.radius)
    assert problem is not None
    assert "goal 2000,0 lies outside the arena 'open arena'" in problem
    assert "(700, 2700) mm" in problem


def test_a_goal_on_an_obstacle_or_against_a_wall_is_refused_naming_it():
    from exmor.khepera.twin.world_file import load_world

    world = load_world(WORLDS / "one_obstacle.toml")
    box = world.obstacles[0]
    cx, cy = (box.bounds()[0] + box.bounds()[2]) / 2, (box.bounds()[1] + box.bounds()[3]) / 2
    x0, y0, h0 = world.start_pose
    # the obstacle's centre, in the start frame
    dx, dy = cx - x0, cy - y0
    goal = Goal(math.cos(h0) * dx + math.sin(h0) * dy, -math.sin(h0) * dx + math.cos(h0) * dy)
    problem = goal_problem(world, (x0, y0, h0), goal, KHEPERA_I.radius)
    assert problem is not None and "would overlap obstacle[0]" in problem
    assert f"radius {KHEPERA_I.radius:g} mm" in problem
    assert goal_problem(world, (x0, y0, h0), Goal(0, 0), KHEPERA_I.radius) is None  # start
    # 10 mm from the wall: inside the arena, but the body would overlap the wall
    arena = builtin_world("goal")
    problem = goal_problem(arena, arena.start_pose, Goal(0, -(700 - 10)), KHEPERA_I.radius)
    assert problem is not None and "would overlap the arena wall" in problem


def test_exmor_run_refuses_an_unreachable_goal_before_the_run():
    err = io.StringIO()
    args = SimpleNamespace(goal="2000,0", world=None, port=None, seed=0, ideal=False,
                           level=None, avoid=None, forward=None, goal_controller=None,
                           add_level=[], max_time=None, map=None, map_storage=None,
                           map_sensors=None, cell=None, map_out=None, options=None, log=None,
                           json=False, bundle=None, from_bundle=None)
    assert run_command(args, io.StringIO(), err) == EXIT_BAD_INPUT
    assert "exmor run: goal 2000,0 lies outside the arena" in err.getvalue()
    with pytest.raises(GoalRefused):
        build_session(Experiment(level="goal", goal=Goal(2000, 0)))


def test_exmor_compare_refuses_every_unreachable_goal_before_any_run():
    err = io.StringIO()
    args = SimpleNamespace(files=[RULES / "fig7a_turn_then_go.rules"], level="goal",
                           world=WORLDS / "one_obstacle.toml",
                           goals=["100,0", "5000,0", "0,-5000"], seeds=1, ideal=True,
                           max_time=None, avoid=None, options=None, jobs=1, csv=None)
    assert compare_command(args, io.StringIO(), err) == EXIT_BAD_INPUT
    text = err.getvalue()
    assert "--goals: goal 5000,0 lies outside" in text
    assert "--goals: goal 0,-5000 lies outside" in text
    assert "[" not in text  # refused before the progress bar of any run


def test_on_a_real_robot_nothing_is_known_of_the_arena_and_nothing_is_refused():
    with twin_on_pty() as (_, device):  # another process: to us a serial device
        session = build_session(Experiment(level="goal", port=device, goal=Goal(5000, 0)))
        try:
            assert session.link.twin is None
            assert twin_goal_problem(session.link, Experiment(level="goal"),
                                     Goal(5000, 0)) is None
        finally:
            session.close()
