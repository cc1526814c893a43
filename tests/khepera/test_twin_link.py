"""The driver against the twin: every command, faults, retries, stops, timing, URLs."""

import pytest
import serial

from exmor.clock import SimClock
from exmor.khepera.driver import Khepera
from exmor.khepera.errors import ConnectionLost, LinkTimeout, ProtocolError
from exmor.khepera.ports import CannotOpen, connect, open_port
from tests.conftest import WORLDS


def test_every_command_through_the_driver(twin):
    assert twin.version() == ("5.02", "5.01")
    twin.set_speed_pid(3800, 800, 100)
    twin.set_position_pid(3000, 20, 4000)
    twin.set_profile(20, 64, 20, 64)
    twin.set_position(0, 0)
    assert twin.position() == (0, 0)
    twin.set_speed(8, 8)
    assert twin.speed() == (8, 8)
    before = twin.port.clock.now()
    twin.port.clock.sleep(0.5)
    left, right = twin.position()
    elapsed = twin.port.clock.now() - before
    assert left == right and 8 * 100 * 0.5 <= left <= 8 * 100 * (elapsed + 0.01)
    twin.stop()
    assert twin.speed() == (0, 0)
    assert len(twin.proximity()) == 8 and all(v == 0 for v in twin.proximity())
    assert all(0 <= v <= 1023 for v in twin.ambient())
    assert 0 <= twin.analog(0) <= 1023
    twin.set_led(0, 1)
    assert twin.port.robot.leds[0]
    twin.set_led(0, 2)
    assert not twin.port.robot.leds[0]
    twin.move_to(left + 100, right - 100)
    twin.port.clock.sleep(3.0)
    status = twin.motion_status()
    assert status.left.on_target and status.right.on_target
    assert twin.position() == (left + 100, right - 100)


def test_closing_stops_the_motors_seen_in_the_transcript(twin_url):
    with connect(twin_url()) as robot:
        robot.set_speed(10, 10)
        port = robot.port
    assert port.device.transcript[-1].command == b"D,0,0"
    assert port.robot.speeds() == (0, 0)


def test_an_exception_in_the_block_still_stops_the_motors(twin_url):
    with pytest.raises(ZeroDivisionError):
        with connect(twin_url()) as robot:
            robot.set_speed(-7, 7)
            port = robot.port
            1 / 0
    assert port.device.transcript[-1].command == b"D,0,0"
    assert port.robot.speeds() == (0, 0)


@pytest.mark.parametrize("inject", ["drop_next", "garble_next", "noise_next", "reset_next"])
def test_one_fault_is_survived_by_a_retry(twin, inject):
    getattr(twin.port.faults, inject)()
    assert twin.position() == (0, 0)
    assert twin.retried == 1
    assert twin.port.faults.injected, "the fault was not injected"


def test_a_late_reply_is_drained_not_taken_for_the_next_command(twin):
    twin.set_speed(0, 0)
    twin.port.faults.late_next(seconds=0.5)
    twin.set_position(3, 4)  # first attempt times out, the retry succeeds
    assert twin.retried == 1
    twin.port.clock.sleep(1.0)  # the late `g` has arrived by now
    assert twin.position() == (3, 4)


def test_reset_mid_run_stops_the_robot_and_clears_the_counters(twin):
    twin.set_speed(10, 10)
    twin.port.clock.sleep(0.2)
    twin.port.faults.reset_next()
    assert twin.position() == (0, 0)  # the banner came instead of the reply; the retry reads
    assert twin.port.robot.speeds() == (0, 0)


def test_a_reply_that_never_comes_times_out_in_bounded_simulated_time(twin):
    for _ in range(3):
        twin.port.faults.drop_next(after=_)
    t0 = twin.port.clock.now()
    with pytest.raises(LinkTimeout):
        twin.proximity()
    assert twin.port.clock.now() - t0 == pytest.approx(3 * 0.2, abs=0.05)


def test_the_port_vanishing_is_connection_lost_and_close_does_not_hang(twin):
    twin.port.faults.disconnect_after(1)
    twin.set_speed(5, 5)
    with pytest.raises(ConnectionLost):
        twin.position()
    twin.close()
    with pytest.raises(serial.SerialException):
        twin.port.write(b"N\n")


def test_a_wrong_baud_rate_is_a_clear_error(twin_url):
    with connect(twin_url(robot_baud=38400), baud=9600, retries=1) as robot:
        with pytest.raises((ProtocolError, LinkTimeout)):
            robot.version()


def test_simulated_time_follows_the_cable(twin_url):
    for baud in (9600, 38400):
        robot = connect(twin_url(delay=0), baud=baud)
        t0 = robot.port.clock.now()
        robot.position()  # "H\n" out, "h,0,0\r\n" back
        assert robot.port.clock.now() - t0 == pytest.approx(9 * 11 / baud)
        robot.close()


def test_same_seed_same_run_with_noise(twin_url):
    def run(seed):
        clock = SimClock()
        robot = connect(twin_url(WORLDS / "one_obstacle.toml", seed=seed, noise=True), clock=clock)
        readings = []
        robot.set_speed(6, 4)
        for _ in range(30):
            readings.append((robot.proximity(), robot.position()))
            clock.sleep(0.05)
        pose = robot.port.robot.pose
        robot.close()
        return readings, pose

    assert run(5) == run(5)
    assert run(5)[1] != run(6)[1]


def test_the_url_names_its_unknown_option():
    with pytest.raises(CannotOpen) as err:
        open_port("ksim://?wrold=x.toml")
    assert "unknown option 'wrold'" in str(err.value)
    assert "world" in str(err.value)


def test_a_missing_world_file_is_named(tmp_path):
    missing = tmp_path / "nowhere.toml"
    with pytest.raises(CannotOpen) as err:
        open_port(f"ksim://?world={missing}")
    assert str(missing) in str(err.value)


def test_a_missing_device_is_a_clear_error():
    with pytest.raises(CannotOpen) as err:
        open_port("/dev/ttyDoesNotExist0")
    assert "cannot open /dev/ttyDoesNotExist0" in str(err.value)


def test_a_shared_clock_and_a_banner_on_open(twin_url):
    clock = SimClock(10.0)
    port = open_port(twin_url(banner=1), clock=clock)
    assert port.clock is clock
    robot = Khepera(port)
    assert robot.version() == ("5.02", "5.01")  # the banner is drained, not taken as a reply
    robot.close()


def test_on_wall_time_the_twin_moves_in_real_time(twin_url):
    import time

    with connect(twin_url(clock="wall"), baud=38400) as robot:
        robot.set_position(0, 0)
        robot.set_speed(10, 10)
        t0 = time.monotonic()
        time.sleep(0.2)
        left, _ = robot.position()
        elapsed = time.monotonic() - t0
        # at least the distance 0.2 s of real time gives; at most what the time taken allows
        assert 10 * 100 * 0.2 <= left <= 10 * 100 * (elapsed + 0.05)
