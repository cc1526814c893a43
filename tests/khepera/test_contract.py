"""One contract, run against the twin and, given `--robot=DEVICE`, against a real Khepera.

Everything here is safe on a desk: the robot moves a few millimetres at low speed.
"""

from __future__ import annotations

import pytest

from exmor.clock import WallClock
from exmor.khepera.ports import connect


def pytest_generate_tests(metafunc):
    if "link" in metafunc.fixturenames:
        targets = ["twin"]
        device = metafunc.config.getoption("--robot")
        if device:
            targets.append(device)
        metafunc.parametrize("link", targets, indirect=True)


@pytest.fixture
def link(request, twin_url):
    """(driver, clock) for the twin or for the real robot named on the command line."""
    if request.param == "twin":
        robot = connect(twin_url())
        clock = robot.port.clock
    else:
        baud = request.config.getoption("--robot-baud")
        robot = connect(request.param, baud=baud, timeout=1.0)
        clock = WallClock()
    yield robot, clock
    robot.close()


def test_versions_are_two_fields(link):
    robot, _ = link
    bios, proto = robot.version()
    assert bios and proto


def test_sensors_give_eight_ten_bit_values(link):
    robot, _ = link
    for values in (robot.proximity(), robot.ambient()):
        assert len(values) == 8
        assert all(0 <= v <= 1023 for v in values)


def test_counters_preset_and_read_back(link):
    robot, _ = link
    robot.set_position(1234, -567)
    assert robot.position() == (1234, -567)
    robot.set_position(0, 0)
    assert robot.position() == (0, 0)


def test_slow_forward_motion_counts_forward(link):
    robot, clock = link
    robot.set_position(0, 0)
    robot.set_speed(3, 3)
    assert robot.speed() == (3, 3)
    clock.sleep(0.3)
    robot.stop()
    left, right = robot.position()
    assert left > 0 and right > 0
    assert robot.speed() == (0, 0)


def test_position_mode_reaches_a_near_target(link):
    robot, clock = link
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
    assert 0 <= robot.analog(0) <= 1023
