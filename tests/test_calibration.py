"""IR calibration profiles: inverting readings, the file format, and measuring on the twin."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from exmor.body import KHEPERA_I
from exmor.calibration import (CalibrationError, CalibrationProfile, SensorTable,
                               builtin_profile, load_profile, parse_profile, save_profile)
from exmor.calibration.twin import (DEFAULT_DISTANCES, calibration_world, facing_pose,
                                    measure_on_twin, shipped_profile)
from exmor.calibration.measure import monotone_non_increasing
from exmor.khepera.profiles import robot_profile
from exmor.khepera.twin.robot import SimRobot
from exmor.khepera.twin.world_file import parse_world

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "exmor" / "data" / "calibration"

DISTANCES = [10, 20, 30, 40, 50]
RAWS = {
    0: [800, 400, 200, 100, 50],
    1: [1023, 1023, 600, 300, 20],  # saturated up to 20 mm
    2: [900, 500, 500, 250, 5],  # a flat run at 20-30 mm; the last point below threshold
    3: [700, 350, 175, 90, 45],
    4: [6, 5, 4, 3, 2],  # weak: never above the threshold (8)
    5: [1000, 600, 300, 150, 75],
    6: [500, 250, 125, 60, 30],
    7: [500, 250, 125, 60, 30],
}


def profile_text(threshold: int = 8, extra: str = "") -> str:
    lines = ['name = "test"', 'light = "darkness"', f"detection_threshold = {threshold}",
             f"distances = {DISTANCES}", extra]
    for sensor, raws in RAWS.items():
        lines += [f"[sensor.{sensor}]", f"raw = {raws}"]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def profile() -> CalibrationProfile:
    return parse_profile(profile_text(), "test.toml")


# --- inverting readings -------------------------------------------------------------------

@pytest.mark.parametrize("sensor", [0, 3, 5])
def test_a_measured_reading_gives_its_measured_distance_exactly(profile, sensor):
    for distance, raw in zip(DISTANCES, RAWS[sensor]):
        assert profile.distance(sensor, raw) == distance


def test_between_points_the_distance_is_linear_in_the_reading(profile):
    assert profile.distance(0, 600) == pytest.approx(15.0)
    assert profile.distance(0, 300) == pytest.approx(25.0)
    assert profile.distance(0, 75) == pytest.approx(45.0)
    assert profile.distance(3, 350 + 0.25 * 350) == pytest.approx(17.5)


@given(st.floats(0, 1023), st.floats(0, 1023), st.integers(0, 7))
def test_a_brighter_reading_never_means_farther(a, b, sensor):
    prof = parse_profile(profile_text(), "test.toml")
    low, high = sorted((a, b))
    assert prof.distance(sensor, high) <= prof.distance(sensor, low)


def test_a_reading_brighter_than_any_measured_gives_the_nearest_distance(profile):
    assert profile.distance(0, 900) == 10
    assert profile.distance(0, 1023) == 10
    assert profile.distance(5, 1023) == 10


def test_a_saturated_run_reads_as_its_nearest_distance(profile):
    # Sensor 1 reads 1023 at 10 and at 20 mm: a 1023 can mean either; the cautious answer.
    assert profile.distance(1, 1023) == 10
    assert profile.distance(1, 1022) == pytest.approx(20 + 10 * 1 / 423)


def test_a_flat_run_reads_as_its_nearest_point_and_interpolates_outside_it(profile):
    assert profile.distance(2, 500) == 20
    assert profile.distance(2, 400) == pytest.approx(30 + 10 * 100 / 250)
    assert profile.distance(2, 700) == pytest.approx(15)


def test_readings_at_or_below_the_threshold_mean_nothing_seen(profile):
    assert profile.distance(0, 8) == math.inf
    assert profile.distance(0, 0) == math.inf
    # Sensor 2's last point (5) is below the threshold: 9 interpolates towards it.
    assert profile.distance(2, 9) == pytest.approx(40 + 10 * (250 - 9) / 245)


def test_readings_below_the_farthest_measured_mean_nothing_seen(profile):
    assert profile.distance(0, 49) == math.inf
    assert profile.distance(0, 50) == 50
    assert profile.distance(1, 19.5) == math.inf


def test_a_weak_sensor_sees_nothing_unless_it_rises_above_the_threshold(profile):
    assert not profile.seen_by(4) and profile.seen_by(0)
    assert [profile.distance(4, raw) for raw in range(0, 9)] == [math.inf] * 9
    assert profile.distance(4, 9) == 10  # brighter than anything measured: nearest


def test_distances_beyond_max_range_mean_nothing_seen():
    prof = parse_profile(profile_text(extra="max_range = 35"), "test.toml")
    assert prof.max_range == 35
    assert prof.distance(0, 200) == 30
    assert prof.distance(0, 160) == pytest.approx(34)
    assert prof.distance(0, 140) == math.inf
    assert prof.distance(0, 100) == math.inf


@given(st.lists(st.integers(0, 1023), min_size=8, max_size=8))
def test_distances_of_a_reply_are_the_distances_of_each_sensor(raws):
    prof = parse_profile(profile_text(), "test.toml")
    assert prof.distances(raws) == tuple(prof.distance(i, r) for i, r in enumerate(raws))


# --- the file format ----------------------------------------------------------------------

def test_to_toml_reads_back_equal(profile, tmp_path):
    assert parse_profile(profile.to_toml()) == profile
    save_profile(tmp_path / "p.toml", profile)
    assert load_profile(tmp_path / "p.toml") == profile


def test_a_profile_names_its_robot_and_its_largest_reading(tmp_path):
    epuck = parse_profile(profile_text(40, 'robot = "epuck"\nmax_raw = 4095').replace(
        "raw = [1023", "raw = [4000"), "e.toml")
    assert (epuck.robot, epuck.max_raw) == ("epuck", 4095)
    assert parse_profile(epuck.to_toml(), "again.toml") == epuck
    # a Khepera's profile says neither (1023 and khepera1 are the defaults)
    plain = parse_profile(profile_text(), "k.toml")
    assert (plain.robot, plain.max_raw) == ("khepera1", 1023)
    assert "robot" not in plain.to_toml() and "max_raw" not in plain.to_toml()


def test_a_reading_above_the_robots_largest_is_refused_at_its_position():
    text = profile_text(8).replace("raw = [1023", "raw = [4000")
    with pytest.raises(CalibrationError) as err:
        parse_profile(text, "k.toml")
    assert "k.toml:" in str(err.value) and "expected a number from 0 to 1023, got 4000" in str(
        err.value)
    with pytest.raises(CalibrationError, match="max_raw: expected a whole number from 1 to "
                                               "65535"):
        parse_profile(profile_text(8, "max_raw = 0"), "k.toml")


def test_optional_keys_take_their_defaults(profile):
    assert profile.name == "test" and profile.light == "darkness"
    assert profile.max_range == 50 and profile.measured == ""
    unnamed = parse_profile(profile_text().replace('name = "test"\n', ""), "lab/bright.toml")
    assert unnamed.name == "bright"


def test_a_measured_profile_reads_back_equal():
    prof = measure_on_twin("daylight", (5, 10, 20, 40, 60), samples=3, seed=4)
    assert "measure_on_twin('daylight'" in prof.measured
    assert parse_profile(prof.to_toml()) == prof


def _replace(old: str, new: str) -> str:
    text = profile_text()
    assert old in text
    return text.replace(old, new, 1)


ERRORS = [
    (_replace("detection_threshold = 8", "detection_threshold = 2000"),
     "t.toml:3:23: detection_threshold: expected a whole number from 0 to 1023 (readings at "
     "or below it mean nothing seen), got 2000"),
    (_replace("detection_threshold = 8", "detection_threshold = 8.5"),
     "t.toml:3:23: detection_threshold: expected a whole number from 0 to 1023 (readings at "
     "or below it mean nothing seen), got 8.5"),
    (_replace("detection_threshold = 8\n", ""),
     "t.toml:1:1: detection_threshold: missing; expected a whole number from 0 to 1023 "
     "(readings at or below it mean nothing seen)"),
    (_replace('light = "darkness"\n', ""),
     't.toml:1:1: light: missing; expected a non-empty string such as "darkness"'),
    (_replace('light = "darkness"', "light = 3"),
     't.toml:2:9: light: expected a non-empty string such as "darkness", got 3'),
    (_replace("distances = [10, 20, 30, 40, 50]", "distances = [10, 20, 20, 40, 50]"),
     "t.toml:4:13: distances: expected increasing distances (mm), but 20 follows 20"),
    (_replace("distances = [10, 20, 30, 40, 50]", 'distances = [10, "20", 30, -40, 50]'),
     't.toml:4:13: distances[1]: expected a positive number (mm), got "20"\n'
     "t.toml:4:13: distances[3]: expected a positive number (mm), got -40"),
    (_replace("distances = [10, 20, 30, 40, 50]", "distances = [10]"),
     "t.toml:4:13: distances: expected a list of at least 2 increasing distances (mm), "
     "got [10]"),
    (_replace("raw = [800, 400, 200, 100, 50]", "raw = [800, 400, 200, 100]"),
     "t.toml:7:7: sensor.0.raw: expected 5 values, one per distance, got 4"),
    (_replace("raw = [800, 400, 200, 100, 50]", 'raw = [800, "x", 200, 1024, 50]'),
     't.toml:7:7: sensor.0.raw[1]: expected a number from 0 to 1023, got "x"\n'
     "t.toml:7:7: sensor.0.raw[3]: expected a number from 0 to 1023, got 1024"),
    (_replace("raw = [800, 400, 200, 100, 50]", "raw = [800, 400, 200, 210, 50]"),
     "t.toml:7:7: sensor.0.raw: the readings must not rise with distance (nearer reads "
     "brighter): 200 at 30 mm, then 210 at 40 mm"),
    (_replace("[sensor.3]\nraw = [700, 350, 175, 90, 45]\n", ""),
     "t.toml:1:1: sensor.3: missing; expected a table [sensor.3] with raw = [5 values, one "
     "per distance]"),
    (_replace("[sensor.3]", "[sensor.8]"),
     "t.toml:1:1: sensor.3: missing; expected a table [sensor.3] with raw = [5 values, one "
     "per distance]\n"
     "t.toml:12:2: sensor.8: unknown sensor; expected sensors 0 to 7"),
    (_replace("raw = [700, 350, 175, 90, 45]", "raw = [700, 350, 175, 90, 45]\nmean = 1"),
     "t.toml:14:1: sensor.3.mean: unknown key; allowed in a sensor table: raw"),
    (_replace('name = "test"', 'name = "test"\ncolour = "white"'),
     "t.toml:2:1: colour: unknown key; allowed at the top level: name, light, measured, "
     "robot, max_raw, detection_threshold, max_range, distances, sensor"),
    (profile_text(extra="max_range = 60"),
     "t.toml:5:13: max_range: expected a number from 10 to 50 (mm, within the measured "
     "distances), got 60"),
    (_replace("distances = [10, 20, 30, 40, 50]\n", ""),
     "t.toml:1:1: distances: missing; expected a list of at least 2 increasing distances "
     "(mm)"),
    ('name = "x"\nlight = "darkness"\ndetection_threshold = 5\ndistances = [1, 2]\n',
     "t.toml:1:1: sensor: missing; expected tables [sensor.0] .. [sensor.7], each with "
     "raw = [...]"),
    ("name = \n", "t.toml:1:8: Invalid value (TOML syntax)"),
]


@pytest.mark.parametrize(("text", "message"), ERRORS)
def test_a_bad_profile_is_refused_with_every_problem_and_its_position(text, message):
    with pytest.raises(CalibrationError) as caught:
        parse_profile(text, "t.toml")
    assert str(caught.value) == message
    assert caught.value.problems == tuple(message.split("\n"))


def test_an_unreadable_or_binary_file_is_refused_by_name(tmp_path):
    with pytest.raises(CalibrationError, match=r"nothing\.toml: cannot read the calibration "
                       r"profile \(No such file or directory\)"):
        load_profile(tmp_path / "nothing.toml")
    binary = tmp_path / "latin1.toml"
    binary.write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    with pytest.raises(CalibrationError, match=r"latin1\.toml:1:12: the file is not UTF-8 text "
                       r"\(byte 0xE9 cannot be read\)"):
        load_profile(binary)


@given(st.text(max_size=300))
@settings(max_examples=200)
def test_any_text_gives_a_profile_or_a_calibration_error(text):
    try:
        parse_profile(text, "any.toml")
    except CalibrationError:
        pass


@given(st.lists(st.sampled_from(profile_text().splitlines() + [
    "raw = [1, 2]", "[sensor]", "sensor = 3", "distances = []", "max_range = nan",
    "detection_threshold = -1", "[sensor.0.raw]", "raw = [inf]", "light = \"\"",
    'measured = 1979-05-27', "sensor.2 = { raw = [1, 1, 1, 1, 1] }"]), max_size=25))
@settings(max_examples=300)
def test_shuffled_profile_lines_give_a_profile_or_a_calibration_error(lines):
    try:
        parse_profile("\n".join(lines), "any.toml")
    except CalibrationError:
        pass


def test_tables_and_profiles_built_in_code_are_checked_too():
    with pytest.raises(CalibrationError, match="must not rise"):
        SensorTable((10, 20), (100, 200))
    with pytest.raises(CalibrationError, match="distances must increase"):
        SensorTable((20, 10), (200, 100))
    with pytest.raises(CalibrationError, match="numbers only"):
        SensorTable((10, 20), ("a", 1))  # type: ignore[arg-type]
    table = SensorTable((10, 20), (200, 100))
    with pytest.raises(CalibrationError, match="needs 8 sensor tables"):
        CalibrationProfile("x", "darkness", (table,) * 7, 5, 20)
    with pytest.raises(CalibrationError, match="max_range must be from 10 to 20 mm"):
        CalibrationProfile("x", "darkness", (table,) * 8, 5, 25)


# --- measuring on the twin ----------------------------------------------------------------

@pytest.fixture(scope="module")
def ideal_profiles() -> dict[str, CalibrationProfile]:
    return {light: measure_on_twin(light, noise=False) for light in ("darkness", "daylight")}


def test_facing_pose_puts_the_sensor_square_to_the_wall_at_the_distance():
    for sensor in range(8):
        x, y, h = facing_pose(sensor, 12.0, wall_y=500.0, x=300.0)
        pose = KHEPERA_I.sensors[sensor]
        mount = (x + math.cos(h) * pose.x - math.sin(h) * pose.y,
                 y + math.sin(h) * pose.x + math.cos(h) * pose.y)
        assert mount == pytest.approx((300.0, 488.0))
        assert math.degrees(h + pose.direction) == pytest.approx(90.0)


def _wall_on_the_right(light: str) -> SimRobot:
    """An arena of our own: a white box whose left face is x = 400."""
    world = parse_world(f'width = 800\nheight = 600\nlight = "{light}"\n'
                        "start = { x = 100, y = 300 }\n"
                        '[[obstacle]]\nshape = "box"\nx = 400\ny = 100\nw = 100\nh = 400\n')
    return SimRobot(world, seed=0, wheel_noise=0.0, ir_noise=False, ambient_noise=0.0)


def _reading_facing_right_wall(robot: SimRobot, sensor: int, distance: float) -> int:
    """Place the robot so `sensor` points along +x at the face x = 400, `distance` away."""
    pose = KHEPERA_I.sensors[sensor]
    h = -pose.direction
    x = 400 - distance - (math.cos(h) * pose.x - math.sin(h) * pose.y)
    y = 300 - (math.sin(h) * pose.x + math.cos(h) * pose.y)
    robot.place(x, y, h)
    return robot.proximity()[sensor]


@pytest.mark.parametrize("light", ["darkness", "daylight"])
@pytest.mark.parametrize("sensor", [2, 3, 0, 5])
def test_an_ideal_profile_inverts_the_twins_own_readings(ideal_profiles, light, sensor):
    profile = ideal_profiles[light]
    robot = _wall_on_the_right(light)
    for distance in (15, 25, 35, 45, 17.5, 27.5, 37.5, 42.5, 52.5):
        raw = _reading_facing_right_wall(robot, sensor, distance)
        if raw == 1023:  # saturated (sensor 5 in daylight, nearer than ~24 mm)
            assert profile.distance(sensor, raw) <= distance
            continue
        assert profile.distance(sensor, raw) == pytest.approx(distance, abs=2.0)


def test_an_ideal_profile_of_the_weak_sensor_cannot_tell_distances(ideal_profiles):
    table = ideal_profiles["darkness"].sensors[4]
    assert max(table.raw) <= 4  # Table 1: 2 counts at 40 mm


def test_noise_sets_the_threshold_at_the_floor_and_hides_the_weak_sensor():
    prof = measure_on_twin("darkness", (5, 20, 40, 60), samples=20, seed=3)
    assert prof.detection_threshold == 6  # the twin's noise floor: random 0..6
    assert not prof.seen_by(4)
    assert all(prof.seen_by(i) for i in (0, 1, 2, 3, 5, 6, 7))
    ideal = measure_on_twin("darkness", (5, 20, 40, 60), noise=False)
    assert ideal.detection_threshold == 0


def test_measuring_refuses_what_it_cannot_do():
    with pytest.raises(ValueError, match="increasing positive"):
        measure_on_twin("darkness", (10, 5))
    with pytest.raises(ValueError, match="body would touch it"):
        measure_on_twin("darkness", (1, 10), noise=False)
    with pytest.raises(ValueError, match="samples must be at least 1"):
        measure_on_twin("darkness", samples=0)
    with pytest.raises(ValueError, match="lights darkness, daylight, not 'candle'"):
        calibration_world("candle")


@given(st.lists(st.floats(0, 1023), max_size=20))
def test_pooling_makes_any_sequence_non_increasing_and_keeps_its_sum(values):
    pooled = monotone_non_increasing(values)
    assert len(pooled) == len(values)
    assert all(b <= a + 1e-9 for a, b in zip(pooled, pooled[1:]))
    assert sum(pooled) == pytest.approx(sum(values), abs=1e-6)
    falling = sorted(values, reverse=True)
    assert monotone_non_increasing(falling) == falling


# --- the shipped profiles -----------------------------------------------------------------

@pytest.mark.parametrize("light", ["darkness", "daylight"])
def test_the_shipped_profiles_load(light):
    prof = builtin_profile(light)
    assert prof.light == light
    assert prof.distances_mm == DEFAULT_DISTANCES
    assert prof == load_profile(DATA / f"{light}.toml")


@pytest.mark.parametrize("light", ["darkness", "daylight"])
def test_the_shipped_profiles_match_an_ideal_measurement(ideal_profiles, light):
    shipped, ideal = builtin_profile(light), ideal_profiles[light]
    for sensor in (0, 1, 2, 3, 5, 6, 7):
        for distance, raw in zip(ideal.distances_mm, ideal.sensors[sensor].raw):
            if 20 <= raw <= 950:  # clear of the floor and of clipping at 1023
                assert shipped.distance(sensor, raw) == pytest.approx(distance, abs=2.5), (
                    f"sensor {sensor} at {distance} mm")


@pytest.mark.parametrize("robot", ["khepera1", "khepera2", "epuck"])
@pytest.mark.parametrize("light", ["darkness", "daylight"])
def test_the_shipped_profiles_are_what_their_documented_call_measures(light, robot):
    shipped = builtin_profile(light, robot)
    assert shipped_profile(light, robot_profile(robot)) == shipped, (
        "the twin changed: regenerate with exmor.calibration.twin.write_shipped_profiles()")
    assert shipped.robot == robot


def test_a_robot_without_shipped_profiles_is_told_so():
    with pytest.raises(CalibrationError, match="no built-in calibration profile for the "
                                               "robot 'khepera9'"):
        builtin_profile("darkness", "khepera9")


def test_an_unknown_light_has_no_builtin_profile():
    with pytest.raises(CalibrationError, match="no built-in calibration profile for light "
                       "'candle'; built-in: darkness, daylight"):
        builtin_profile("candle")


def test_the_wrong_lights_profile_misjudges_distances(ideal_profiles):
    """The paper's lesson: keep the light as it was when the sensors were measured."""
    dark_readings, day_readings = (ideal_profiles[light] for light in ("darkness", "daylight"))
    daylight, darkness = builtin_profile("daylight"), builtin_profile("darkness")
    for sensor in (0, 2, 3, 5):
        for index, distance in enumerate(DEFAULT_DISTANCES):
            if not 15 <= distance <= 55:
                continue
            in_the_dark = dark_readings.sensors[sensor].raw[index]
            in_daylight = day_readings.sensors[sensor].raw[index]
            # Dark readings are dimmer than daylight ones: read with the daylight profile
            # obstacles seem farther than they are (the robot would bump into them) ...
            error = 5 if distance <= 35 else 0.5  # the flat middle of the curve is worst
            assert daylight.distance(sensor, in_the_dark) > distance + error
            # ... and daylight readings with the darkness profile seem nearer.
            if in_daylight < 1023:
                assert darkness.distance(sensor, in_daylight) < distance - error


def test_the_calibration_module_does_not_load_the_twin():
    probe = "import exmor.calibration, sys; print(any(m.startswith('exmor.khepera') " \
            "for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True, cwd=ROOT)
    assert out.stdout.strip() == "False"
