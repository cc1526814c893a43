"""Runs on the e-puck's twin, from the command line as a student starts them: the same
levels, rules and maps as on a Khepera, through GCtronic's protocol, its steps and its
sensors. Each assertion is what a user would check: the goal is reached, the odometry
follows the true path, the records name the robot, the exploration completes."""

from __future__ import annotations

import io

from exmor.behaviours.command import MotionCommand
from exmor.behaviours.explore.recovery import backed_against
from exmor.body import KHEPERA_I, SENSOR_NAMES
from exmor.calibration import load_profile
from exmor.calibration.guide import GuidedPositioner
from exmor.cli import main
from exmor.khepera.profiles import PROFILES
from exmor.khepera.twin.rooms import generate_room
from exmor.session.experiment import Experiment, build_session
from exmor.session.options import Options, RobotOptions
from tests.conftest import ROOT
from tests.session.test_robot_choice import EMPTY, odometry_error, run_json

EPUCK = {"model": "epuck", "title": "e-puck"}
WORLDS = ROOT / "examples" / "worlds"


def test_an_epuck_goal_run_reaches_its_goal_and_its_odometry_follows_its_path(capsys):
    code, result, err = run_json(capsys, "--robot", "epuck", "--goal", "300,200,90")
    assert code == 0, err
    assert result["outcome"] == "goal_reached" and result["robot"] == EPUCK
    assert result["goal_error"]["distance"] <= 20.0  # true: 10 mm tolerance, plus slip
    assert result["message"] == "the goal was reached"  # truly there: nothing to add
    assert odometry_error(result) < 0.05 * result["path_length"]  # noise on: slip


def test_an_epuck_pushing_against_a_vertex_says_it_reached_only_by_odometry(capsys, tmp_path):
    # Room 23013's triangle points its vertex between the e-puck's front sensors, which
    # do not see it: the robot pushes there for seconds while its step counters run on to
    # the goal. The run's message says where the robot truly is.
    world = tmp_path / "room.toml"
    world.write_text(generate_room(23013).to_toml())
    code, result, err = run_json(capsys, "--robot", "epuck", "--world", str(world),
                                 "--seed", "23013", "--goal", "235,7", "--max-time", "60")
    assert code == 0, err
    assert result["outcome"] == "goal_reached" and result["goal_error"]["distance"] > 100
    assert 2.0 < result["contact_time"] < result["sim_time"]
    assert result["collisions"] < 20  # a few contacts, not one per control cycle
    distance = round(result["goal_error"]["distance"])
    assert result["message"] == (f"the goal was reached by the odometry; truly {distance} mm "
                                 f"off, after pushing {result['contact_time']:.1f} s")


def test_an_epucks_control_cycle_is_30_ms_unless_the_options_set_one(capsys, tmp_path):
    # Its link would allow 8 ms; the shipped levels were written for a Khepera's slower
    # cycle, and the twin's wall time grows with every tick.
    code, result, err = run_json(capsys, "--robot", "epuck", "--goal", "300,200",
                                 "--max-time", "3")
    assert code == 0, err
    assert abs(result["sim_time"] / result["ticks"] - 0.03) < 0.001
    options = tmp_path / "fast.toml"
    options.write_text("[loop]\nperiod = 0.01\n")
    code, result, err = run_json(capsys, "--robot", "epuck", "--goal", "300,200",
                                 "--max-time", "3", "--options", str(options))
    assert code == 0, err
    assert abs(result["sim_time"] / result["ticks"] - 0.01) < 0.001
    code, result, err = run_json(capsys, "--goal", "300,200", "--max-time", "3")  # Khepera I
    assert code == 0, err
    assert result["sim_time"] / result["ticks"] > 0.05  # as fast as 9600 baud allows


def test_an_epuck_run_through_a_ksim_url_is_the_epuck_twin(capsys):
    code, result, err = run_json(capsys, "--robot", "epuck", "--port",
                                 "ksim://?seed=1&noise=0", "--max-time", "5")
    assert code == 0, err
    assert result["robot"] == EPUCK and result["path_length"] > 100
    assert odometry_error(result) < 0.005 * result["path_length"]


def test_an_epuck_explores_the_shipped_room_with_four_obstacles_completely():
    options = Options(robot=RobotOptions(model="epuck"))
    session = build_session(Experiment(level="explore", world=WORLDS / "several_obstacles.toml",
                                       ideal=True, seed=1, max_time=400, options=options))
    try:
        result = session.run()
    finally:
        session.close()
    report = result.extra["exploration"]
    # it once circled a triangle near the wall until the time limit: the sighting that
    # started the circle lay in a sector of the outer wall's ring, never explained
    assert report["complete"], report["reason"]
    assert report["coverage"] >= 0.95 and report["obstacles"]["found"] == 4
    assert report["revisits"] <= 2


def test_a_back_off_ends_when_the_rear_sees_something_near():
    back = MotionCommand(-40.0, 0.0)
    far = (float("inf"),) * 8
    assert not backed_against(back, far)
    assert backed_against(back, far[:6] + (10.0, far[7]))
    assert not backed_against(MotionCommand(40.0, 0.0), far[:6] + (10.0, 10.0))


def test_calibrate_measures_the_epucks_twin_on_its_own_scale(capsys, tmp_path):
    out = tmp_path / "epuck.toml"
    assert main(["calibrate", "--robot", "epuck", "--ideal", "--out", str(out)]) == 0
    profile = load_profile(out)
    assert (profile.robot, profile.max_raw) == ("epuck", 4095)
    assert profile.name == "on the e-puck twin, darkness"
    assert max(profile.sensors[0].raw) > 1023  # 12-bit readings near the wall
    assert profile.sensors[0].distances[0] == 5


def test_sensors_are_named_where_they_look_on_each_robot():
    assert KHEPERA_I.sensor_names == SENSOR_NAMES  # the paper's names
    assert PROFILES["epuck"].body.sensor_names == (
        "left 90°", "left 46°", "left 17°", "right 17°", "right 46°", "right 90°",
        "right 152°", "left 151°")
    asked = io.StringIO()
    guide = GuidedPositioner(asked, io.StringIO("\n"), PROFILES["epuck"].body.sensor_names)
    guide.place(3, 20)
    assert asked.getvalue().startswith("Sensor 3 (right 17°): turn the robot")
