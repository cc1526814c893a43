"""IR proximity and ambient light: Table 1, the curve, surfaces, noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from exmor.body import KHEPERA_I
from exmor.khepera.twin.infrared import (KHEPERA_I_CURVE, STEEP_CURVE, TABLE_1, InfraredModel,
                                         InfraredSettings, ResponseCurve, flat_wall_response)
from exmor.khepera.twin.robot import SimRobot
from exmor.khepera.twin.world import Obstacle, World

SENSORS = KHEPERA_I.sensors


def arena(light: str = "darkness", obstacles=()) -> World:
    return World("ir", 1000, 1000, light=light, start=(500, 500, 0), obstacles=obstacles)


def face_bottom_wall(r: SimRobot, sensor: int, distance: float, tilt_deg: float = 0.0) -> None:
    """Place the robot so that `sensor` points at the wall y = 0 from `distance` mm away."""
    s = SENSORS[sensor]
    heading = -math.pi / 2 - s.direction + math.radians(tilt_deg)
    c, si = math.cos(heading), math.sin(heading)
    mount_x, mount_y = 500.0, distance
    x = mount_x - (c * s.x - si * s.y)
    y = mount_y - (si * s.x + c * s.y)
    r.place(x, y, heading)


@pytest.mark.parametrize("light", ["darkness", "daylight"])
def test_table_1_is_reproduced_exactly_without_noise(light):
    r = SimRobot(arena(light), ir_noise=False, wheel_noise=0)
    readings = []
    for i in range(8):
        face_bottom_wall(r, i, 40.0)
        readings.append(r.proximity()[i])
    assert tuple(readings) == TABLE_1[light]


@pytest.mark.parametrize("light", ["darkness", "daylight"])
def test_table_1_within_ten_percent_on_average_with_noise(light):
    r = SimRobot(arena(light), seed=12, wheel_noise=0)
    for i, expected in enumerate(TABLE_1[light]):
        face_bottom_wall(r, i, 40.0)
        values = np.array([r.proximity()[i] for _ in range(200)])
        if expected >= 7:
            assert abs(values.mean() - expected) <= 0.1 * expected
            assert values.std() > 0  # the noise is really there
        else:  # the weak sensor 4 in darkness sits below the noise floor
            assert values.max() <= 6


def test_gains_come_from_the_flat_wall_response_not_fudge_factors():
    model = InfraredModel(KHEPERA_I, arena("daylight"))
    assert model.gains * flat_wall_response(InfraredSettings()) == pytest.approx(
        np.array(TABLE_1["daylight"], dtype=float))


def test_readings_fall_with_distance_strictly_while_above_zero():
    r = SimRobot(arena(), ir_noise=False, wheel_noise=0)
    model = r._infrared
    for i in (0, 2, 5):
        values = []
        for d in np.arange(5.0, 90.0, 0.5):  # the body edge is ~4 mm beyond sensor 0
            face_bottom_wall(r, i, d)
            values.append(model.reflected(r.pose)[i])
        values = np.array(values)
        positive = values > 0
        assert np.all(np.diff(values[positive]) < 0)
        assert values[-1] == 0.0


def test_strong_sensors_saturate_below_about_10_mm_and_fade_out_by_70_mm():
    r = SimRobot(arena(), ir_noise=False, wheel_noise=0)
    strongest = 5
    for d, check in [(8, lambda v: v == 1023), (15, lambda v: v < 1023),
                     (55, lambda v: v > 50), (72, lambda v: v < 10), (85, lambda v: v == 0)]:
        face_bottom_wall(r, strongest, d)
        assert check(r.proximity()[strongest]), d


def test_nothing_in_range_reads_zero_or_the_noise_floor():
    exact = SimRobot(arena(), ir_noise=False, wheel_noise=0)
    assert exact.proximity() == (0,) * 8
    noisy = SimRobot(arena(), seed=2, wheel_noise=0)
    values = np.array([noisy.proximity() for _ in range(100)])
    assert values.max() <= 6 and values.min() >= 0
    assert len(np.unique(values)) > 1  # random floor values, not a constant


def test_black_surface_reads_lower_than_white_at_the_same_distance():
    readings = {}
    for surface, reflectance in (("white", 1.0), ("black", 0.3)):
        world = arena(obstacles=(Obstacle.box(560, 300, 100, 400, reflectance=reflectance),))
        r = SimRobot(world, ir_noise=False, wheel_noise=0)
        # Sensor 2 (left 10 deg) points at the box face x = 560 from 40 mm.
        s = SENSORS[2]
        heading = -s.direction
        x = 520 - (math.cos(heading) * s.x - math.sin(heading) * s.y)
        y = 500 - (math.sin(heading) * s.x + math.cos(heading) * s.y)
        r.place(x, y, heading)
        readings[surface] = r.proximity()[2]
    assert readings["white"] == TABLE_1["darkness"][2]
    assert 0 < readings["black"] < readings["white"]
    assert readings["black"] == pytest.approx(0.3 * readings["white"], abs=1)


def test_sensor_facing_away_from_every_wall_reads_the_floor():
    r = SimRobot(arena(), seed=5, wheel_noise=0)
    face_bottom_wall(r, 2, 20.0)  # front sensor close to the wall, rear sensors see nothing
    for _ in range(50):
        values = r.proximity()
        assert values[2] > 300
        assert values[6] <= 6 and values[7] <= 6
    exact = SimRobot(arena(), ir_noise=False, wheel_noise=0)
    face_bottom_wall(exact, 2, 20.0)
    assert exact.proximity()[6] == exact.proximity()[7] == 0


def test_oblique_wall_reads_lower_than_head_on():
    r = SimRobot(arena(), ir_noise=False, wheel_noise=0)
    face_bottom_wall(r, 3, 40.0)
    head_on = r.proximity()[3]
    face_bottom_wall(r, 3, 40.0, tilt_deg=35)
    assert 0 < r.proximity()[3] < head_on


def test_curve_shape():
    for curve in (KHEPERA_I_CURVE, STEEP_CURVE):
        d = np.linspace(0, 79.9, 800)
        s = curve(d)
        assert curve(np.array([40.0]))[0] == pytest.approx(1.0)
        assert np.all(np.diff(s) < 0)
        assert curve(np.array([80.0, 95.0, np.inf])).tolist() == [0.0, 0.0, 0.0]


def test_curve_rejects_a_table_that_could_not_be_inverted():
    with pytest.raises(ValueError):
        ResponseCurve((0, 10, 20), (2.0, 2.0, 0.0))
    with pytest.raises(ValueError):
        ResponseCurve((0, 10, 20), (2.0, 1.0, 0.5))


def test_ambient_levels_offsets_and_noise():
    dark = SimRobot(arena("darkness"), ambient_noise=0.0, wheel_noise=0).ambient()
    bright = SimRobot(arena("daylight"), ambient_noise=0.0, wheel_noise=0).ambient()
    assert all(480 <= v <= 520 for v in dark) and len(set(dark)) > 1
    assert all(50 <= v < 300 for v in bright)
    assert max(bright) < min(dark)
    noisy = SimRobot(arena("darkness"), seed=9, ambient_noise=0.05, wheel_noise=0)
    samples = np.array([noisy.ambient() for _ in range(300)])
    assert np.all(np.abs(samples / np.array(dark) - 1) <= 0.05 + 0.002)
    assert samples.std(axis=0).min() > 0
    assert np.abs(samples.mean(axis=0) - np.array(dark)).max() < 5


def test_ambient_never_goes_below_the_floor():
    settings = InfraredSettings(ambient_levels=(("darkness", 500.0), ("daylight", 10.0)))
    model = InfraredModel(KHEPERA_I, arena("daylight"), settings)
    assert min(model.ambient()) == 50


def test_readings_are_eight_integers_in_range():
    world = World("close", 200, 200, start=(100, 100, 0),
                  obstacles=(Obstacle.circle(150, 100, 15),))
    r = SimRobot(world, seed=1)
    for _ in range(20):
        values = r.proximity()
        assert len(values) == 8 and all(isinstance(v, int) and 0 <= v <= 1023 for v in values)
