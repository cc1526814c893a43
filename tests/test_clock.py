"""Clocks: simulated, wall, and simulated time paced against the wall."""

import time

import pytest

from exmor.clock import PacedClock, SimClock, WallClock


def test_sim_clock_jumps_and_never_goes_back():
    clock = SimClock()
    clock.sleep(2.5)
    clock.sleep_until(1.0)
    assert clock.now() == 2.5


def test_paced_clock_as_fast_as_possible_is_simulated_time():
    clock = PacedClock(rate=None)
    t0 = time.perf_counter()
    clock.sleep(3600)
    assert clock.now() == 3600
    assert time.perf_counter() - t0 < 1.0  # an hour in (far) less than a second


def test_paced_clock_takes_real_time_at_its_rate():
    clock = PacedClock(rate=4.0)
    t0 = time.perf_counter()
    clock.sleep(0.4)
    assert clock.now() == pytest.approx(0.4)
    assert time.perf_counter() - t0 >= 0.1  # 0.4 s of run time at 4x is at least 0.1 s


def test_paced_clock_refuses_a_bad_rate():
    with pytest.raises(ValueError):
        PacedClock(rate=0)


def test_wall_clock_rate_change_keeps_time_continuous():
    clock = WallClock(rate=1.0)
    before = clock.now()
    clock.rate = 10.0
    assert clock.now() >= before
