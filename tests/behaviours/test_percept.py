"""Goal geometry (start frame to the rules' right-positive angles) and the rule inputs."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from exmor.behaviours import (Goal, MotionCommand, Percept, Pose, goal_geometry,
                              wrap_degrees)
from exmor.language import level_variables

from .helpers import percept


def test_a_goal_straight_ahead_has_no_bearing():
    g = goal_geometry(Pose(), Goal(300, 0))
    assert (g.rho, g.alpha, g.beta) == (300, 0, None)


def test_a_goal_to_the_right_has_a_positive_bearing():
    g = goal_geometry(Pose(), Goal(100, -100))  # y is to the LEFT, so -100 is right
    assert g.alpha == pytest.approx(45.0)
    assert goal_geometry(Pose(), Goal(100, 100)).alpha == pytest.approx(-45.0)


def test_the_bearing_is_measured_from_the_heading():
    facing_left = Pose(0, 0, math.pi / 2)
    assert goal_geometry(facing_left, Goal(0, 200)).alpha == pytest.approx(0.0)
    # the goal straight ahead of the start now lies to the robot's right
    assert goal_geometry(facing_left, Goal(200, 0)).alpha == pytest.approx(90.0)


def test_a_goal_behind_is_at_180_not_minus_180():
    assert goal_geometry(Pose(), Goal(-100, 0)).alpha == 180.0


def test_beta_is_the_turn_right_still_needed_to_face_the_goal_heading():
    assert goal_geometry(Pose(), Goal(0, 0, 90)).beta == pytest.approx(-90.0)  # turn left
    assert goal_geometry(Pose(), Goal(0, 0, -30)).beta == pytest.approx(30.0)  # turn right
    turned = Pose(0, 0, math.radians(170))
    assert goal_geometry(turned, Goal(0, 0, -170)).beta == pytest.approx(-20.0)  # wrapped


def test_standing_on_the_goal_leaves_no_bearing():
    g = goal_geometry(Pose(50, 20, 1.0), Goal(50, 20))
    assert g.rho == 0 and g.alpha == 0


@given(st.floats(-1e6, 1e6))
def test_wrapped_angles_lie_in_the_half_open_interval(angle):
    wrapped = wrap_degrees(angle)
    assert -180 < wrapped <= 180
    assert math.isclose(math.cos(math.radians(wrapped)), math.cos(math.radians(angle)),
                        abs_tol=1e-6)


@pytest.mark.parametrize("text, goal", [
    ("300,-100", Goal(300, -100)),
    (" 300 , -100 , 90 ", Goal(300, -100, 90)),
    ("0.5,2.25,-45.5", Goal(0.5, 2.25, -45.5)),
])
def test_goals_parse(text, goal):
    assert Goal.parse(text) == goal


@pytest.mark.parametrize("text, words", [
    ("300", "1 part"),
    ("1,2,3,4", "4 parts"),
    ("300,left", "Y 'left'"),
    ("a,2", "X 'a'"),
    ("1,2,nan", "HEADING in '1,2,nan' must be finite"),
    ("1,,2", "Y ''"),
])
def test_bad_goal_text_says_what_a_goal_looks_like(text, words):
    with pytest.raises(ValueError) as info:
        Goal.parse(text)
    assert 'a goal is "X,Y" or "X,Y,HEADING"' in str(info.value)
    assert words in str(info.value)


def test_a_goal_needs_finite_numbers():
    with pytest.raises(ValueError, match="heading"):
        Goal(1, 2, math.inf)


def test_inputs_without_a_goal_are_the_variables_of_a_level_without_one():
    p = percept(distances={2: 35.0}, command=MotionCommand(40, -30))
    inputs = p.inputs()
    assert set(inputs) == level_variables("avoid")
    assert inputs["ir2"] == 35.0 and inputs["ir0"] == math.inf
    assert inputs["raw2"] == 500 and inputs["amb5"] == 450
    assert (inputs["v"], inputs["phi"]) == (40, -30)


def test_inputs_with_a_goal_are_the_variables_of_the_goal_level():
    p = percept(goal=Goal(100, -100, -90), pose=Pose(0, 0, 0))
    inputs = p.inputs()
    assert set(inputs) == level_variables("goal")
    assert inputs["rho"] == pytest.approx(math.hypot(100, 100))
    assert inputs["alpha"] == pytest.approx(45.0)
    assert inputs["beta"] == pytest.approx(90.0)


def test_a_goal_without_heading_needs_no_turn():
    assert percept(goal=Goal(100, 0)).inputs()["beta"] == 0.0


def test_a_percept_needs_eight_values_per_sensor_family():
    with pytest.raises(ValueError, match="8 raw values, got 7"):
        Percept(0.0, (0,) * 7, (0,) * 8, (math.inf,) * 8, Pose(), MotionCommand())


def test_lists_become_tuples_so_a_percept_stays_unchanged():
    p = Percept(0.0, [0] * 8, [1] * 8, [math.inf] * 8, Pose(), MotionCommand())
    assert isinstance(p.raw, tuple) and isinstance(p.distances, tuple)
