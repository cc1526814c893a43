"""The twin's physics per robot profile: wheel units, position mode, the IR model's numbers
(the Khepera's unchanged, the e-puck's from Webots' calibrated table)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from exmor.khepera.infrared_response import EPUCK_IR, KHEPERA_I_IR, InfraredResponse
from exmor.khepera.profiles import EPUCK, KHEPERA_1, KHEPERA_2
from exmor.khepera.twin.infrared import InfraredSettings
from exmor.khepera.twin.robot import SimRobot, profile_ir_settings
from exmor.khepera.twin.wheels import WheelController
from exmor.khepera.twin.world import World

WEBOTS_TABLE = {5: 2133.33, 10: 1465.73, 15: 601.46, 20: 383.84, 30: 234.93, 40: 158.03,
                50: 120.0, 60: 104.09}
"""Webots' e-puck distance sensor table (mm -> value) where the twin's cone follows it."""


def arena(light: str = "darkness") -> World:
    return World("ir", 1000, 1000, light=light, start=(500, 500, 0))


def face_bottom_wall(robot: SimRobot, sensor: int, distance: float) -> None:
    """Place the robot so that `sensor` points at the wall y = 0 from `distance` mm."""
    s = robot.body.sensors[sensor]
    heading = -math.pi / 2 - s.direction
    c, si = math.cos(heading), math.sin(heading)
    robot.place(500.0 - (c * s.x - si * s.y), distance - (si * s.x + c * s.y), heading)


# -- wheels -----------------------------------------------------------------------------

def test_a_khepera_speed_unit_is_exactly_one_pulse_per_tick():
    assert WheelController(units=KHEPERA_1.units).pulses_per_tick == 1.0
    assert WheelController(units=KHEPERA_2.units).pulses_per_tick == 1.0


def test_an_epuck_wheel_counts_steps_per_second_and_has_no_position_mode():
    wheel = WheelController(units=EPUCK.units)  # no J unit: constructing it must not fail
    wheel.set_speed(1500)
    assert wheel.commanded_speed == 1000  # the e-puck1's limit
    wheel.start_tick()
    wheel.run(100)  # one second of ticks
    assert wheel.position == pytest.approx(1000.0)
    with pytest.raises(ValueError, match="no position mode"):
        wheel.set_target(10)
    with pytest.raises(ValueError, match="no position mode"):
        wheel.set_profile(20, 64)


def test_an_epuck_twin_drives_at_its_steps_speed():
    robot = SimRobot(arena(), wheel_noise=0, ir_noise=False, profile=EPUCK)
    robot.set_speed(600, 600)
    robot.advance_to(2.5)
    assert robot.counters() == (1500, 1500)
    assert robot.pose[0] - 500 == pytest.approx(1500 * EPUCK.units.mm_per_pulse)
    robot.set_speed(-300, 300)  # on the spot: omega = 2 v / wheel base
    robot.advance_to(3.5)
    v = 300 * EPUCK.units.mm_per_pulse
    assert robot.pose[2] == pytest.approx(2 * v / EPUCK.body.wheel_base)


# -- the IR model's numbers ---------------------------------------------------------------

def test_the_khepera_profiles_ir_settings_are_the_default_ones():
    assert profile_ir_settings(KHEPERA_1) == InfraredSettings()
    assert profile_ir_settings(KHEPERA_2) == InfraredSettings()  # no Khepera II curve yet


@pytest.mark.parametrize("sensor", range(8))
def test_an_epuck_sensor_head_on_follows_the_webots_table(sensor):
    robot = SimRobot(arena(), wheel_noise=0, ir_noise=False, profile=EPUCK)
    for mm, value in WEBOTS_TABLE.items():
        face_bottom_wall(robot, sensor, mm)
        reading = robot.proximity()[sensor]
        if mm == 40:
            assert reading == 158  # the gains are set here
        assert reading == pytest.approx(value, rel=0.04), mm
    face_bottom_wall(robot, sensor, 85)
    assert robot.proximity()[sensor] == 0


def test_the_epuck_reads_the_same_in_daylight_and_up_to_4095():
    dark = SimRobot(arena("darkness"), wheel_noise=0, ir_noise=False, profile=EPUCK)
    day = SimRobot(arena("daylight"), wheel_noise=0, ir_noise=False, profile=EPUCK)
    for robot in (dark, day):
        face_bottom_wall(robot, 3, 20)
    assert dark.proximity() == day.proximity()
    noisy = SimRobot(arena(), seed=4, wheel_noise=0, profile=EPUCK)
    face_bottom_wall(noisy, 3, 4)  # about as near as the body lets the sensor come
    values = np.array([noisy.proximity()[3] for _ in range(200)])
    assert values.max() <= 4095 and values.min() > 2000  # far beyond a Khepera's 1023


def test_epuck_noise_is_six_percent_and_its_floor_28():
    exact = SimRobot(arena(), wheel_noise=0, ir_noise=False, profile=EPUCK)
    robot = SimRobot(arena(), seed=3, wheel_noise=0, profile=EPUCK)
    for r in (exact, robot):
        face_bottom_wall(r, 2, 30)
    clean = exact._infrared.reflected(exact.pose)[2]
    values = np.array([robot.proximity() for _ in range(400)])
    front = values[:, 2]
    assert np.all(np.abs(front - clean) <= 0.06 * clean + 0.5)  # +-6 %, then rounded
    assert np.abs(front - clean).max() > 0.04 * clean  # and it really spreads that far
    assert values[:, 6].max() <= 27  # facing away: below the floor, random 0..27
    assert len(np.unique(values[:, 6])) > 1


def test_epuck_ambient_light_is_high_in_the_dark_and_lower_in_daylight():
    dark = SimRobot(arena("darkness"), ambient_noise=0, wheel_noise=0, profile=EPUCK).ambient()
    day = SimRobot(arena("daylight"), ambient_noise=0, wheel_noise=0, profile=EPUCK).ambient()
    assert all(3850 <= v <= 3950 for v in dark) and len(set(dark)) > 1
    assert max(day) < min(dark)
    noisy = SimRobot(arena("darkness"), seed=1, ambient_noise=0.05, wheel_noise=0,
                     profile=EPUCK)
    assert max(max(noisy.ambient()) for _ in range(200)) <= 4095


def test_an_ir_response_must_give_each_sensor_a_value_under_each_light():
    with pytest.raises(ValueError, match="8 values per sensor row"):
        InfraredResponse(**{**vars(EPUCK_IR), "at_40mm": (("darkness", (158,) * 7),
                                                           ("daylight", (158,) * 8))})
    with pytest.raises(ValueError, match="same light conditions"):
        InfraredResponse(**{**vars(KHEPERA_I_IR), "ambient_levels": (("darkness", 500.0),)})
