"""One contract for every robot profile, run against each profile's twin and, given
`--robot=DEVICE` (and `--robot-model`, a Khepera I unless given), against a real robot.

Everything here is safe on a desk: the robot moves a few millimetres at low speed. Speeds
and distances are chosen in mm/s and mm and converted through the profile, so that the same
test means the same motion on a Khepera (pulses per 10 ms) and on an e-puck (steps/s).
"""

from __future__ import annotations

import pytest

from exmor.clock import WallClock
from exmor.khepera.errors import UnsupportedCommand
from exmor.khepera.ports import connect
from exmor.khepera.profiles import PROFILES, robot_profile

SLOW_MM_S = 25.0


def pytest_generate_tests(metafunc):
    if "link" in metafunc.fixturenames:
        targets = [f"twin:{name}" for name in PROFILES]
        device = metafunc.config.getoption("--robot")
        if device:
            targets.append(f"{metafunc.config.getoption('--robot-model')}:{device}")
        metafunc.parametrize("link", targets, indirect=True)


@pytest.fixture
def link(request, twin_url):
    """(driver, clock) for a profile's twin or for the real robot named on the command line."""
    where, _, what = request.param.partition(":")
    if where == "twin":
        robot = connect(twin_url(robot=what), baud=robot_profile(what).default_baud)
        clock = robot.port.clock
    else:
        profile = robot_profile(where)
        baud = request.config.getoption("--robot-baud") or profile.default_baud
        robot = connect(what, baud=baud, timeout=1.0, profile=profile)
        clock = WallClock()
    yield robot, clock
    robot.close()


def slow(robot) -> int:
    """A slow speed (25 mm/s) in the robot's own units."""
    return round(robot.profile.units.mm_s_to_speed_units(SLOW_MM_S))


def test_the_twin_is_the_model_asked_for(link, request):
    robot, _ = link
    where, _, what = request.node.callspec.params["link"].partition(":")
    assert robot.profile is robot_profile(what if where == "twin" else where)
    if where == "twin":
        assert robot.port.robot.profile is robot.profile


def test_versions_are_non_empty_text(link):
    robot, _ = link
    versions = robot.version()
    assert len(versions) == 2 and all(versions)


def test_sensors_give_eight_values_in_the_robots_range(link):
    robot, _ = link
    profile = robot.profile
    for values, top in ((robot.proximity(), profile.proximity_max),
                        (robot.ambient(), profile.ambient_max)):
        assert len(values) == 8
        assert all(0 <= v <= top for v in values)


def test_counters_preset_and_read_back(link):
    robot, _ = link
    robot.set_position(1234, -567)
    assert robot.position() == (1234, -567)
    robot.set_position(0, 0)
    assert robot.position() == (0, 0)


def test_slow_forward_motion_counts_forward_by_about_the_distance(link):
    robot, clock = link
    robot.set_position(0, 0)
    speed = slow(robot)
    robot.set_speed(speed, speed)
    assert robot.speed() == (speed, speed)
    clock.sleep(0.4)
    robot.stop()
    left, right = robot.position()
    mm = robot.profile.units.mm_per_pulse
    # 25 mm/s for 0.4 s (plus the exchanges' time): about 10 mm on every robot
    assert 7 <= left * mm <= 16 and 7 <= right * mm <= 16
    assert robot.speed() == (0, 0)


def test_position_mode_reaches_a_near_target_where_the_robot_has_one(link):
    robot, clock = link
    if robot.profile.verbs.move_to is None:
        with pytest.raises(UnsupportedCommand, match="has no command to move the wheels"):
            robot.move_to(60, 60)
        return
    robot.set_position(0, 0)
    robot.set_profile(5, 32, 5, 32)
    robot.move_to(60, 60)  # 5 mm
    for _ in range(40):
        clock.sleep(0.1)
        status = robot.motion_status()
        if status.left.on_target and status.right.on_target:
            break
    assert status.left.on_target and status.right.on_target
    left, right = robot.position()
    assert abs(left - 60) <= 2 and abs(right - 60) <= 2
    robot.set_profile(20, 64, 20, 64)


def test_leds_and_analog_channel(link):
    robot, _ = link
    robot.set_led(0, 1)
    robot.set_led(0, 0)
    if robot.profile.verbs.analog is None:
        with pytest.raises(UnsupportedCommand):
            robot.analog(0)
    else:
        assert 0 <= robot.analog(0) <= 1023
