"""The sensor model's settings, readings, and placing readings from a percept."""

import math

import pytest

from exmor.body import KHEPERA_I
from exmor.maps import Reading, SensorModel, readings_from_percept
from exmor.maps.model import check_sensors
from exmor.maps.view import checked
from tests.maps.helpers import percept_at


def test_defaults_are_the_ir_cone():
    model = SensorModel()
    assert (model.cone_width_deg, model.range_error, model.max_range, model.min_range) == \
        (30.0, 5.0, 60.0, 0.0)
    assert model.cone_width == pytest.approx(math.pi / 6)
    assert model.reach == 65.0


@pytest.mark.parametrize("settings, word", [
    ({"cone_width_deg": 0.0}, "cone width"),
    ({"cone_width_deg": 180.0}, "cone width"),
    ({"range_error": 0.0}, "range error"),
    ({"min_range": -1.0}, "minimum range"),
    ({"max_range": 10.0, "min_range": 10.0}, "maximum range"),
    ({"max_range": math.nan}, "finite"),
    ({"cone_width_deg": "30"}, "finite"),
])
def test_bad_settings_are_refused_with_their_name(settings, word):
    with pytest.raises(ValueError, match=word):
        SensorModel(**settings)


def test_readings_compose_the_pose_with_the_mount():
    distances = [10.0 * (i + 1) for i in range(8)]
    percept = percept_at(100.0, -50.0, math.pi / 2, distances)
    readings = readings_from_percept(percept, KHEPERA_I, sensors=(0, 2, 6))
    assert len(readings) == 3
    for reading, index in zip(readings, (0, 2, 6)):
        mount = KHEPERA_I.sensors[index]
        # Heading +90°: the robot's x axis is the map's +y, its y axis the map's -x.
        assert reading.x == pytest.approx(100.0 - mount.y)
        assert reading.y == pytest.approx(-50.0 + mount.x)
        assert reading.direction == pytest.approx(math.pi / 2 + mount.direction)
        assert reading.distance == distances[index]


def test_left_sensor_of_a_robot_facing_east_points_north():
    percept = percept_at(0.0, 0.0, 0.0, [math.inf] * 8)
    left = readings_from_percept(percept, sensors=(0,))[0]
    assert left.y > 20 and left.direction == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("sensors", [(8,), (-1,), (0, 0), (True,), ("1",)])
def test_bad_sensor_choices_are_refused(sensors):
    with pytest.raises(ValueError, match="sensor"):
        check_sensors(sensors)


@pytest.mark.parametrize("reading", [
    Reading(math.nan, 0.0, 0.0, 10.0),
    Reading(0.0, 0.0, math.inf, 10.0),
    Reading(0.0, 0.0, 0.0, -1.0),
    Reading(0.0, 0.0, 0.0, math.nan),
])
def test_nonsense_readings_are_refused(reading):
    with pytest.raises(ValueError, match="reading"):
        checked([reading])


def test_nothing_seen_is_a_reading_and_no_reading_is_a_view():
    assert checked([Reading(1.0, 2.0, 0.5, math.inf)]) == (Reading(1.0, 2.0, 0.5, math.inf),)
    assert checked([]) == ()


def test_a_reading_ends_where_its_sensor_sees_something():
    x, y = Reading(10.0, 20.0, math.pi / 2, 30.0).end()
    assert x == pytest.approx(10.0) and y == pytest.approx(50.0)


def test_readings_are_placed_exactly_as_from_frame_places_each_mount():
    import random

    from exmor.geometry import from_frame

    rng = random.Random(3)
    for _ in range(200):
        percept = percept_at(rng.uniform(-900, 900), rng.uniform(-900, 900),
                             rng.uniform(-20, 20), [rng.uniform(0, 70) for _ in range(8)])
        pose = percept.pose
        for reading, mount in zip(readings_from_percept(percept), KHEPERA_I.sensors):
            assert (reading.x, reading.y) == from_frame(mount.x, mount.y,
                                                        (pose.x, pose.y, pose.heading))
            assert reading.direction == pose.heading + mount.direction
