"""Changing a built session between ticks (what the window's Apply does), and asking the core
whether a controller file would do, without opening a link."""

from __future__ import annotations

import pytest

from exmor.behaviours.levels import ForwardLevel, GoalLevel
from exmor.behaviours.percept import Goal
from exmor.session.experiment import Experiment, build_session, controller_problem
from exmor.session.options import GoalOptions, MotorOptions, Options
from tests.conftest import ROOT, WORLDS

RULES = ROOT / "examples" / "rules"


@pytest.fixture
def session():
    s = build_session(Experiment(level="goal", world=WORLDS / "one_obstacle.toml",
                                 goal=Goal(300, 0), max_time=5))
    yield s
    s.close()


def test_new_options_reach_the_levels_and_the_motor_limit(session):
    options = Options().replace(goal=GoalOptions(distance_tolerance=33.0, heading_tolerance=9.0),
                                motor=MotorOptions(speed_limit=7, forward_speed=60.0))
    assert session.apply_options(options) == []
    goal = next(lv for lv in session.levels if isinstance(lv, GoalLevel))
    assert (goal.distance_tolerance, goal.heading_tolerance) == (33.0, 9.0)
    assert session.options.motor.speed_limit == 7
    forward = [lv for lv in session.levels if isinstance(lv, ForwardLevel)]
    assert all(lv.speed == pytest.approx(60.0) for lv in forward)
    result = session.run()  # the limit holds on the wire
    sent = [t.command for t in session.link.robot.port.device.transcript
            if t.command.startswith(b"D,")]
    assert sent and all(abs(int(v)) <= 7 for c in sent for v in c[2:].split(b","))
    assert result.ticks > 5


def test_a_program_that_needs_a_name_the_new_values_lack_keeps_its_old_values(session):
    before = session.options.names
    lacking = Options().replace(names=before.without("ir", "far"))  # avoid.rules uses far
    problems = session.apply_options(lacking)
    assert problems and any("far" in p for p in problems)
    avoid = next(lv for lv in session.levels if lv.name == "avoid")
    assert avoid.controller.slot.names.get("ir", "far") == before.get("ir", "far")


def test_the_start_pose_is_known_before_the_run_starts(session):
    x, y, heading = session.start_world_pose
    assert (x, y) == pytest.approx((60.0, 60.0)) and heading == pytest.approx(1.5707963, abs=1e-6)


def test_controller_problem_says_why_a_file_will_not_do_without_opening_a_link(tmp_path):
    exp = Experiment(level="avoid", port="/dev/does-not-exist")
    assert controller_problem(exp, "avoid", RULES / "avoid.rules") is None
    assert controller_problem(exp, "goal", RULES / "goal_smooth.rules") is None
    fuzzy = ROOT / "examples" / "fuzzy"
    assert controller_problem(exp, "avoid", fuzzy / "avoid.fcl") is None
    wrong_level = controller_problem(exp, "avoid", fuzzy / "goal_approach.fcl")
    assert wrong_level is not None and "goal_approach.fcl:" in wrong_level  # reads rho, alpha
    broken = tmp_path / "broken.rules"
    broken.write_text("ir2<farr; v=0, phi=0\n")
    message = controller_problem(exp, "avoid", broken)
    assert message is not None and message.startswith(f"{broken}:1:")
    missing = controller_problem(exp, "avoid", tmp_path / "missing.rules")
    assert missing.startswith(f"{tmp_path / 'missing.rules'}: error: cannot read the file")
