"""Robot profiles: the Khepera I's is today's numbers; a Khepera II twin moves in its units."""

from __future__ import annotations

import math
import os
import time

import pytest
from exmor import units
from exmor.body import KHEPERA_I
from exmor.clock import SimClock
from exmor.khepera.ports import CannotOpen, connect
from exmor.khepera.profiles import KHEPERA_1, KHEPERA_2, PROFILES, robot_profile
from tests.conftest import TEST_WORLDS, twin_on_pty

WORLD = TEST_WORLDS / "big_empty.toml"


def test_the_khepera_i_profile_is_the_numbers_the_link_has_always_used():
    u = KHEPERA_1.units
    assert u.mm_per_pulse == units.MM_PER_PULSE
    assert u.speed_unit_mm_s == units.SPEED_UNIT_MM_S  # the same float, bit for bit
    assert u.max_speed_units == units.MAX_SPEED_UNITS
    assert KHEPERA_1.body is KHEPERA_I
    assert KHEPERA_1.baud_rates == (9600, 19200, 38400) and KHEPERA_1.stop_bits == 2


def test_the_khepera_ii_adds_two_rates_and_has_its_own_units_and_body():
    assert KHEPERA_2.baud_rates == (9600, 19200, 38400, 57600, 115200)
    assert KHEPERA_2.units.mm_per_pulse == 0.08
    assert KHEPERA_2.units.speed_unit_mm_s == pytest.approx(8.0)
    assert KHEPERA_2.body.radius == 35.0 and KHEPERA_2.body.wheel_base == 52.0
    assert len(KHEPERA_2.body.sensors) == 8


def test_a_profile_is_found_by_name_and_an_unknown_one_is_refused_with_the_known_ones():
    assert robot_profile("Khepera2") is KHEPERA_2
    assert set(PROFILES) == {"khepera1", "khepera2", "epuck"}
    with pytest.raises(ValueError, match="unknown robot 'khepera3'; known: khepera1, khepera2, epuck"):
        robot_profile("khepera3")
    with pytest.raises(CannotOpen, match="unknown robot 'khepera3'; known: khepera1"):
        connect(f"ksim://?world={WORLD}&robot=khepera3", clock=SimClock())


@pytest.mark.parametrize("profile", [KHEPERA_1, KHEPERA_2], ids=lambda p: p.name)
def test_the_twin_drives_and_counts_in_the_profiles_units(profile):
    clock = SimClock()
    robot = connect(f"ksim://?world={WORLD}&robot={profile.name}&noise=0", clock=clock)
    x0, y0, _ = robot.port.robot.pose
    robot.set_speed(10, 10)
    clock.sleep(1.0)
    robot.set_speed(0, 0)
    left, right = robot.position()
    x1, y1, _ = robot.port.robot.pose
    robot.close()
    travelled = math.hypot(x1 - x0, y1 - y0)
    # ten speed units for a second, give or take the D command's own wire time
    assert travelled == pytest.approx(10 * profile.units.speed_unit_mm_s, rel=0.02)
    assert left == right
    assert left * profile.units.mm_per_pulse == pytest.approx(travelled, abs=0.5)


def _front_readings_on_a_pty(robot: str, world) -> tuple[int, int]:
    """N's two front values from `exmor twin --pty --robot ROBOT` in `world`, read raw."""
    with twin_on_pty("--robot", robot, "--world", str(world)) as (_, path):
        fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
        try:
            os.write(fd, b"N\n")
            deadline, got = time.monotonic() + 5, b""
            while not got.endswith(b"\r\n"):
                assert time.monotonic() < deadline, got
                got += os.read(fd, 256)
        finally:
            os.close(fd)
    values = [int(v) for v in got.strip().split(b",")[1:]]
    return values[2], values[3]


def test_exmor_twin_serves_the_robot_asked_for_on_a_pty(tmp_path):
    # A wall 45 mm ahead of the centre: the Khepera II's sensors sit on a 30 mm ring (the
    # Khepera I's on 25 mm), so its front pair is nearer the wall and reads more.
    world = tmp_path / "wall_ahead.toml"
    world.write_text('width = 400\nheight = 400\nstart = { x = 200, y = 200, heading = 0 }\n'
                     '[[obstacle]]\nshape = "wall"\nfrom = [250, 100]\nto = [250, 300]\n'
                     'thickness = 10\n', encoding="utf-8")
    k1 = _front_readings_on_a_pty("khepera1", world)
    k2 = _front_readings_on_a_pty("khepera2", world)
    assert min(k1) > 0 and k2[0] > k1[0] and k2[1] > k1[1], (k1, k2)
