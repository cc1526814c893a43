"""Differential drive: exact kinematics, profiles, encoders, noise and collisions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from exmor.body import KHEPERA_I
from exmor.khepera.twin.motion import TICK_S, DifferentialDrive
from exmor.khepera.twin.robot import SimRobot
from exmor.khepera.twin.world import Obstacle, World
from exmor.units import ACCEL_UNIT_MM_S2, MM_PER_PULSE

BIG = World("big", 3000, 3000, start=(1500, 1500, 0))
R = KHEPERA_I.radius
B = KHEPERA_I.wheel_base


def robot(world: World = BIG, **kwargs) -> SimRobot:
    kwargs.setdefault("wheel_noise", 0.0)
    kwargs.setdefault("ir_noise", False)
    return SimRobot(world, **kwargs)


def angle_diff(a: float, b: float) -> float:
    return math.remainder(a - b, 2 * math.pi)


def test_straight_run_counts_2000_pulses_and_travels_2000_twelfths_of_a_mm():
    r = robot()
    r.set_speed(10, 10)
    r.advance_to(2.0)
    assert r.counters() == (2000, 2000)
    x, y, heading = r.pose
    assert x - 1500 == pytest.approx(2000 / 12, rel=1e-12)
    assert y == pytest.approx(1500, abs=1e-9) and heading == pytest.approx(0, abs=1e-12)
    assert r.speeds() == (10, 10)


def test_turn_in_place_changes_heading_by_omega_t_exactly():
    r = robot()
    r.set_speed(-5, 5)
    t = 1.37
    r.advance_to(t)
    omega = 100 * MM_PER_PULSE * 10 / B
    assert angle_diff(r.pose[2], omega * t) == pytest.approx(0, abs=1e-12)
    assert r.pose[:2] == pytest.approx((1500, 1500), abs=1e-9)


def test_arc_matches_the_closed_form():
    r = robot()
    r.set_speed(8, 14)
    t = 1.55
    r.advance_to(t)
    vl, vr = 8 * 100 * MM_PER_PULSE, 14 * 100 * MM_PER_PULSE
    v, w = (vl + vr) / 2, (vr - vl) / B
    radius = v / w
    expected = (1500 + radius * math.sin(w * t), 1500 + radius * (1 - math.cos(w * t)))
    assert r.pose[:2] == pytest.approx(expected, abs=1e-9)
    assert angle_diff(r.pose[2], w * t) == pytest.approx(0, abs=1e-12)


def test_arc_in_small_irregular_steps_equals_one_step():
    one, many = robot(), robot()
    for r in (one, many):
        r.set_speed(-7, 12)
    one.advance_to(1.234)
    t = 0.0
    while t < 1.234:
        t = min(1.234, t + 0.0037)
        many.advance_to(t)
    assert many.pose == pytest.approx(one.pose, abs=1e-9)
    assert many.counters() == one.counters()


def test_speed_change_mid_tick_takes_effect_at_once():
    r = robot()
    r.set_speed(10, 10)
    r.advance_to(0.005)
    r.set_speed(0, 0)
    r.advance_to(0.05)
    assert r.counters() == (5, 5)
    assert r.pose[0] - 1500 == pytest.approx(5 / 12)


def test_speed_is_clamped_to_127():
    r = robot()
    r.set_speed(300, -300)
    assert r.speeds() == (127, -127)


def test_counters_round_to_nearest_with_halves_up_also_when_negative():
    r = robot()
    r.set_speed(-3, 3)
    r.advance_to(0.005)  # -1.5 and +1.5 pulses
    assert r.counters() == (-1, 2)
    r.advance_to(0.015)  # -4.5 and +4.5
    assert r.counters() == (-4, 5)


def test_set_counters_presets_the_count():
    r = robot()
    r.set_counters(-100, 250)
    r.set_speed(1, 1)
    r.advance_to(0.1)
    assert r.counters() == (-90, 260)


def test_position_mode_reaches_the_target_exactly_within_the_max_speed():
    r = robot()
    r.set_profile(15, 40, 15, 40)
    r.set_position_target(1000, -500)
    previous, t, increments = r.counters(), 0.0, []
    for k in range(1, 1000):
        t = k * TICK_S
        r.advance_to(t)
        now = r.counters()
        increments.append((now[0] - previous[0], now[1] - previous[1]))
        assert all(abs(s) <= 15 for s in r.speeds())
        previous = now
        if r.motion_status()[0] and r.motion_status()[3]:
            break
    assert r.counters() == (1000, -500)
    assert r.motion_status() == (1, 0, 0, 1, 0, 0)
    assert max(abs(a) for a, _ in increments) <= 15 + 1  # rounding of whole pulses
    # The wheel stays put once there.
    r.advance_to(t + 1.0)
    assert r.counters() == (1000, -500) and r.speeds() == (0, 0)
    assert r._drive.wheels[0].position == 1000.0  # exactly, no rounding drift


def test_position_mode_follows_a_trapezoid_with_the_j_acceleration():
    r = robot()
    r.set_profile(20, 64, 20, 64)
    r.set_position_target(3000, 3000)
    wheel = r._drive.wheels[0]
    a = 64 * ACCEL_UNIT_MM_S2 / MM_PER_PULSE * TICK_S**2  # pulses per tick per tick
    speeds = []
    for k in range(1, 400):
        r.advance_to(k * TICK_S)
        speeds.append(wheel.speed)
    steps = np.diff([0.0] + speeds)
    assert np.all(np.abs(steps) <= a + 1e-9)
    assert max(speeds) == pytest.approx(20)
    assert r.counters() == (3000, 3000)


def test_position_mode_with_irregular_calls_still_lands_exactly():
    r = robot()
    r.set_speed(20, -20)
    r.advance_to(0.5)  # moving away from the coming targets
    r.set_position_target(-321, 123)
    t = 0.5
    while t < 12:
        t += 0.0137
        r.advance_to(t)
    assert r.counters() == (-321, 123)
    assert r.motion_status() == (1, 0, 0, 1, 0, 0)


def test_motion_status_in_speed_mode():
    r = robot()
    r.set_speed(5, -5)
    r.advance_to(0.1)
    assert r.motion_status() == (1, 1, 0, 1, 1, 0)


def test_position_mode_reports_the_remaining_error():
    r = robot()
    r.set_position_target(600, 600)
    r.advance_to(0.2)
    on_left, mode_left, err_left, *_ = r.motion_status()
    assert (on_left, mode_left) == (0, 0)
    assert err_left == 600 - r.counters()[0] > 0


def test_collision_stops_the_body_at_the_wall_while_the_counters_keep_counting():
    world = World("box", 600, 450, start=(300, 100, -90))
    r = robot(world)
    r.set_speed(10, 10)
    lowest = math.inf
    for k in range(1, 301):
        r.advance_to(k * TICK_S)
        lowest = min(lowest, r.pose[1])
    assert lowest >= R
    assert r.pose[1] == pytest.approx(R, abs=0.02)
    assert r.counters() == (3000, 3000)
    assert r.in_contact
    # It met the wall after (100 - R) mm = 87 pulses-worth of ticks; blocked ever since.
    assert r.collisions == pytest.approx(300 - (100 - R) / (10 / 12), abs=2)
    r.set_speed(0, 0)
    r.advance_to(3.1)
    assert not r.in_contact


def test_no_tunnelling_through_a_thin_wall_at_full_speed():
    world = World("thin", 600, 450, start=(100, 225, 0),
                  obstacles=(Obstacle.wall((300, 10), (300, 440), thickness=0.5),))
    r = robot(world)
    r.set_speed(127, 127)
    r.advance_to(2.0)  # one call, 200 ticks of 10.6 mm
    assert r.pose[0] <= 300 - 0.25 - R + 1e-9
    assert r.pose[0] == pytest.approx(300 - 0.25 - R, abs=0.02)


def test_collision_with_a_circle_and_turning_on_the_spot_is_free():
    world = World("pillar", 600, 450, start=(100, 225, 0),
                  obstacles=(Obstacle.circle(200, 225, 30),))
    r = robot(world)
    r.set_speed(15, 15)
    r.advance_to(3.0)
    assert math.hypot(r.pose[0] - 200, r.pose[1] - 225) == pytest.approx(30 + R, abs=0.02)
    r.set_speed(-5, 5)
    before = r.pose
    r.advance_to(4.0)
    assert r.pose[:2] == pytest.approx(before[:2])
    assert angle_diff(r.pose[2], before[2]) == pytest.approx(100 / 12 * 10 / B, abs=1e-9)


def test_blocked_robot_turning_on_an_arc_slides_free_eventually():
    world = World("box", 600, 450, start=(300, 100, -90))
    r = robot(world)
    r.set_speed(10, 10)
    r.advance_to(1.5)
    assert r.in_contact
    r.set_speed(4, 12)  # turns left, away from the wall
    r.advance_to(4.0)
    assert not r.in_contact and r.pose[1] > R + 1


def test_same_seed_same_run_different_seed_different_pose():
    runs = []
    for seed in (7, 7, 8):
        r = SimRobot(BIG, seed=seed, wheel_noise=0.05)
        r.set_speed(10, 10)
        r.advance_to(3.0)
        runs.append((r.pose, r.counters()))
    assert runs[0] == runs[1]
    assert runs[0][0] != runs[2][0]
    # The encoders count the commanded rotation: noise moves the body, not the counts.
    assert runs[0][1] == runs[2][1] == (3000, 3000)


def test_noise_makes_odometry_drift_from_the_true_pose():
    r = SimRobot(BIG, seed=3, wheel_noise=0.1)
    r.set_speed(10, 10)
    r.advance_to(10.0)
    x, y, heading = r.pose
    assert (x, y, heading) != pytest.approx((1500 + 10000 / 12, 1500, 0.0), abs=0.5)


def test_noise_off_draws_nothing_so_seeds_do_not_matter():
    poses = []
    for seed in (1, 2):
        r = SimRobot(BIG, seed=seed, wheel_noise=0.0, ir_noise=False, ambient_noise=0.0)
        r.set_speed(3, 11)
        r.advance_to(2.5)
        r.proximity()
        r.ambient()
        poses.append(r.pose)
    assert poses[0] == poses[1]


def test_drive_without_noise_never_touches_its_generator():
    rng = np.random.default_rng(5)
    state = rng.bit_generator.state
    drive = DifferentialDrive(KHEPERA_I, BIG.geometry, (1500, 1500, 0), rng=rng, wheel_noise=0)
    drive.set_speed(10, 12)
    drive.advance_to(1.0)
    assert rng.bit_generator.state == state


def test_wheel_noise_is_clipped_to_three_standard_deviations():
    sd = 0.2
    rng = np.random.default_rng(11)
    drive = DifferentialDrive(KHEPERA_I, BIG.geometry, (1500, 1500, 0), rng=rng, wheel_noise=sd)
    drive.set_speed(10, 10)
    for k in range(1, 2001):
        drive.advance_to(k * TICK_S)
        assert all(1 - 3 * sd - 1e-12 <= f <= 1 + 3 * sd + 1e-12 for f in drive._factors)


def test_noise_is_drawn_per_tick_not_per_call():
    one = SimRobot(BIG, seed=4, wheel_noise=0.05, ir_noise=False, ambient_noise=0.0)
    many = SimRobot(BIG, seed=4, wheel_noise=0.05, ir_noise=False, ambient_noise=0.0)
    for r in (one, many):
        r.set_speed(9, 13)
    one.advance_to(1.0)
    for k in range(1, 301):
        many.advance_to(k / 300)
    assert many.pose == pytest.approx(one.pose, abs=1e-9)


def test_going_back_in_time_raises():
    r = robot()
    r.advance_to(0.3)
    r.advance_to(0.3)
    assert r.time == 0.3
    with pytest.raises(ValueError):
        r.advance_to(0.29)


CLUTTER = World("clutter", 600, 450, start=(60, 60, 90), obstacles=(
    Obstacle.box(200, 150, 200, 150), Obstacle.circle(480, 330, 40),
    Obstacle.polygon([(80, 250), (160, 270), (150, 360), (120, 300)]),
    Obstacle.wall((300, 0), (300, 100), thickness=4), Obstacle.wall((450, 60), (560, 200))))


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(-127, 127), st.integers(-127, 127),
                          st.floats(0.001, 1.5)), min_size=1, max_size=12),
       st.integers(0, 2**16))
def test_the_body_never_overlaps_anything_whatever_the_commands(commands, seed):
    r = SimRobot(CLUTTER, seed=seed, wheel_noise=0.1, ir_noise=False)
    scene = CLUTTER.geometry
    t = 0.0
    for left, right, duration in commands:
        r.set_speed(left, right)
        t += duration
        r.advance_to(t)
        x, y, _ = r.pose
        assert scene.clearance(x, y)[0][0] >= R - 1e-9


def test_steps_longer_than_the_local_view_are_split_not_falsely_blocked():
    rng = np.random.default_rng(0)
    box = World("box", 600, 450, start=(100, 225, 0))
    drive = DifferentialDrive(KHEPERA_I, box.geometry, (100, 225, 0), rng=rng, wheel_noise=1.0)
    # The largest factors that sd = 1 allows (1 + 3 sd): 42 mm per tick at 127 units.
    drive._pending_left, drive._pending_right = [4.0] * 5, [4.0] * 5
    drive.set_speed(127, 127)
    drive.advance_to(0.05)
    assert drive.collisions == 0
    assert drive.pose[0] == pytest.approx(100 + 5 * 4 * 127 * 100 / 12 * 0.01)


def test_a_body_on_the_end_of_a_polygon_edge_slides_past_the_vertex():
    # Room 11010: driving straight, the body came to rest touching a polygon just where one
    # edge ends in a vertex, 72° to its right; the surface normal there was off by a hair,
    # the slide along it was refused, and the twin held the robot for 42 s while its
    # wheels turned and its odometry ran 1.7 m on.
    pentagon = ((379.0, 535.0), (340.0, 560.0), (294.0, 520.0), (309.0, 475.0),
                (348.0, 447.0), (383.0, 485.0))
    world = World("edge end", 710, 703, start=(267.91221122738057, 511.3007306547428,
                                               math.degrees(1.5688910502518008)),
                  obstacles=(Obstacle.polygon(pentagon),))
    r = robot(world)
    r.set_speed(5, 5)
    r.advance_to(1.0)
    assert r.pose[1] > 511.3 + 30  # 41.7 mm/s for 1 s, some of it lost to the scrape
