"""`exmor calibrate` on the twin, and its step-by-step guidance for a real robot."""

from __future__ import annotations

import argparse
import io
import math

import pytest

from exmor.calibration import builtin_profile, load_profile
from exmor.calibration.twin import calibration_world, twin_placer
from exmor.cli import build_parser
from exmor.khepera.twin.robot import SimRobot
from exmor.commands.calibrate import calibrate_command

FEW = "10,20,30,40,50,60"


def args(*argv: str) -> argparse.Namespace:
    return build_parser().parse_args(["calibrate", *argv])


def test_the_twin_profile_matches_the_shipped_one_where_it_matters(tmp_path):
    out = tmp_path / "dark.toml"
    assert calibrate_command(args("--out", str(out), "--ideal", "--distances", FEW),
                             out=io.StringIO()) == 0
    profile = load_profile(out)
    shipped = builtin_profile("darkness")
    assert profile.light == "darkness"
    for sensor in (0, 2, 3, 5):
        for raw in (150, 300):
            assert profile.distance(sensor, raw) == pytest.approx(
                shipped.distance(sensor, raw), abs=3)


def test_the_light_comes_from_the_world(tmp_path):
    world = tmp_path / "bright.toml"
    world.write_text('width = 600\nheight = 450\nlight = "daylight"\n')
    out = tmp_path / "p.toml"
    assert calibrate_command(args("--world", str(world), "--out", str(out), "--ideal",
                                  "--distances", FEW), out=io.StringIO()) == 0
    assert load_profile(out).light == "daylight"


class TwinBehindTheUser:
    """Stands in for a user's hands: does what each prompt asks, on a twin robot."""

    def __init__(self, robot: SimRobot) -> None:
        self.place = twin_placer(robot)
        self.robot = robot


def test_guided_calibration_on_a_robot_port(tmp_path, monkeypatch):
    # A ksim:// port is driven exactly like a real robot: the program cannot place it,
    # so it asks. The answers come from a "user" who moves the twin as asked.
    robot = SimRobot(calibration_world("darkness"), seed=0, wheel_noise=0, ir_noise=False,
                     ambient_noise=0)
    hands = TwinBehindTheUser(robot)
    prompts = io.StringIO()

    class Answers(io.StringIO):
        def readline(self, *a):
            asked = prompts.getvalue().split("Press Enter when it is there (q and Enter to stop): ")
            text = asked[-2].strip()  # the instruction just printed
            if "nothing within 20 cm" in text:
                robot.place(500, 300, math.pi / 2)
            else:
                sensor = int(text.split()[1])
                distance = float(text.split(",")[-1].split()[0])
                hands.place(sensor, distance)
            return "\n"

    from exmor.khepera import ports

    real_open = ports.open_port
    monkeypatch.setattr(ports, "open_port",
                        lambda target, **kw: real_open(target, robot=robot, **kw))
    out = tmp_path / "robot.toml"
    code = calibrate_command(args("--port", "ksim://", "--out", str(out), "--samples", "1",
                                  "--distances", FEW), out=prompts, answers=Answers())
    assert code == 0, prompts.getvalue()
    text = prompts.getvalue()
    assert "Sensor 0 (left 90°): turn the robot so that this sensor faces a white wall " \
           "squarely, 10 mm from it." in text
    assert text.count("Press Enter") == 1 + 8 * 6
    guided = load_profile(out)
    on_twin = builtin_profile("darkness")
    assert guided.distance(2, 300) == pytest.approx(on_twin.distance(2, 300), abs=3)


def test_the_user_can_stop_and_nothing_is_written(tmp_path):
    out = tmp_path / "never.toml"
    err = io.StringIO()
    code = calibrate_command(args("--port", "ksim://", "--out", str(out)), out=io.StringIO(),
                             err=err, answers=io.StringIO("q\n"))
    assert code == 1
    assert "stopped by the user; nothing was written" in err.getvalue()
    assert not out.exists()


def test_bad_distances_are_refused(tmp_path):
    err = io.StringIO()
    code = calibrate_command(args("--out", str(tmp_path / "x.toml"), "--distances", "30,20"),
                             err=err)
    assert code == 2 and "increasing" in err.getvalue()
