"""SimRobot: the command-level interface the device side calls."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from exmor.khepera.twin.robot import (ANALOG_DEFAULT, DEFAULT_POSITION_PID, DEFAULT_SPEED_PID,
                                      SimRobot)
from exmor.khepera.twin.world import Obstacle, World
from exmor.khepera.twin.world_file import load_world

EXAMPLES = Path(__file__).parents[3] / "examples" / "worlds"
ROOM = load_world(EXAMPLES / "several_obstacles.toml")


def drive_script(r: SimRobot, step: float) -> None:
    """A run with speed changes, a position move and bumps, advanced in steps of `step`."""
    t = 0.0

    def until(end: float) -> None:
        nonlocal t
        while t < end - 1e-12:
            t = min(end, t + step)
            r.advance_to(t)

    r.set_speed(12, 12)
    until(2.0)
    r.set_speed(-6, 9)
    until(3.5)
    r.set_profile(18, 50, 18, 50)
    r.set_position_target(r.counters()[0] + 800, r.counters()[1] + 600)
    until(8.0)
    r.set_speed(15, 14)
    until(12.0)


def test_starts_at_the_world_start_at_time_zero():
    r = SimRobot(ROOM)
    assert r.time == 0.0
    x, y, heading = r.pose
    assert (x, y) == (60, 60) and heading == pytest.approx(math.pi / 2)
    assert r.counters() == (0, 0) and r.speeds() == (0, 0)
    assert r.collisions == 0 and not r.in_contact
    assert r.world is ROOM and r.body.radius == 27.5


def test_many_small_steps_match_one_big_step_without_noise():
    fine, coarse = (SimRobot(ROOM, wheel_noise=0, ir_noise=False) for _ in range(2))
    drive_script(fine, 0.0031)
    drive_script(coarse, 0.5)
    assert fine.counters() == coarse.counters()
    assert fine.pose == pytest.approx(coarse.pose, abs=0.05)
    assert fine.collisions > 0 and fine.collisions == pytest.approx(coarse.collisions, abs=2)


def test_advance_to_backwards_raises():
    r = SimRobot(ROOM)
    r.advance_to(1.0)
    with pytest.raises(ValueError, match="back in time"):
        r.advance_to(0.5)


def test_reading_sensors_does_not_change_the_true_path():
    quiet, chatty = SimRobot(ROOM, seed=21), SimRobot(ROOM, seed=21)
    for r in (quiet, chatty):
        r.set_speed(10, 11)
    for k in range(1, 301):
        t = k * 0.01
        quiet.advance_to(t)
        chatty.advance_to(t)
        chatty.proximity()
        chatty.ambient()
    assert quiet.pose == chatty.pose


def test_same_seed_same_readings():
    a, b = SimRobot(ROOM, seed=3), SimRobot(ROOM, seed=3)
    assert [a.proximity() for _ in range(5)] == [b.proximity() for _ in range(5)]
    c = SimRobot(ROOM, seed=4)
    assert [a.ambient() for _ in range(5)] != [c.ambient() for _ in range(5)]


def test_leds_on_off_toggle():
    r = SimRobot(ROOM)
    assert r.leds == (False, False)
    r.set_led(0, 1)
    r.set_led(1, 2)
    assert r.leds == (True, True)
    r.set_led(1, 2)
    r.set_led(0, 0)
    assert r.leds == (False, False)
    with pytest.raises(ValueError):
        r.set_led(2, 1)
    with pytest.raises(ValueError):
        r.set_led(0, 3)


def test_analog_channels_answer_a_steady_value():
    r = SimRobot(ROOM)
    assert r.analog(0) == r.analog(15) == ANALOG_DEFAULT
    r.analog_values[3] = 700
    assert r.analog(3) == 700
    with pytest.raises(ValueError):
        r.analog(16)


def test_pid_gains_are_stored():
    r = SimRobot(ROOM)
    assert (r.speed_pid, r.position_pid) == (DEFAULT_SPEED_PID, DEFAULT_POSITION_PID)
    r.set_speed_pid(1, 2, 3)
    r.set_position_pid(4, 5, 6)
    assert (r.speed_pid, r.position_pid) == ((1, 2, 3), (4, 5, 6))


def test_place_teleports_and_refuses_overlaps():
    r = SimRobot(ROOM)
    r.place(300, 400, math.pi)
    assert r.pose == pytest.approx((300, 400, math.pi))
    with pytest.raises(ValueError, match=r"obstacle\[1\] \(circle\)"):
        r.place(450, 320, 0)
    with pytest.raises(ValueError, match="arena wall"):
        r.place(10, 200, 0)
    assert r.pose[:2] == pytest.approx((300, 400))


def test_a_start_inside_an_obstacle_is_refused():
    world = World("bad", 600, 450, start=(100, 100, 0), obstacles=(Obstacle.circle(110, 100, 20),))
    with pytest.raises(ValueError, match="overlaps obstacle"):
        SimRobot(world)


def test_motion_status_is_six_integers():
    r = SimRobot(ROOM)
    status = r.motion_status()
    assert len(status) == 6 and all(isinstance(v, int) for v in status)


def push_twice(step: float) -> SimRobot:
    """Drive into the arena's wall for 2 s, back off for 1 s and push again for 1.5 s,
    advancing the twin in steps of `step` s (a control cycle's length)."""
    r = SimRobot(World("box", 400, 300, start=(330, 150, 0)), wheel_noise=0, ir_noise=False)
    t = 0.0
    for speeds, end in (((12, 12), 2.0), ((-12, -12), 3.0), ((12, 12), 4.5)):
        r.set_speed(*speeds)
        while t < end - 1e-12:
            t = min(end, t + step)
            r.advance_to(t)
    return r


@pytest.mark.parametrize("step", [0.008, 0.0123, 0.105])
def test_a_push_is_one_contact_whatever_the_control_cycle(step):
    # An e-puck's cycle (8 ms) leaves some cycles without a physics tick ending in them;
    # counted per cycle, one push against the wall became dozens of contacts.
    r = push_twice(step)
    assert r.contacts == 2
    blocked_seconds = r.collisions * 0.01
    assert blocked_seconds == pytest.approx(push_twice(0.01).collisions * 0.01, abs=0.03)
    assert 1.8 < blocked_seconds < 2.4  # 1.6 s and 0.5 s against the wall
