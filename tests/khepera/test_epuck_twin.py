"""The e-puck twin: GCtronic's ASCII sercom byte for byte, the driver with profile=EPUCK on
it (on simulated time and on a real pseudo-terminal), its units, counters and sensors."""

from __future__ import annotations

import math
import os
import select
import time

import pytest
import serial

from exmor.khepera import epuck_protocol
from exmor.khepera.driver import Khepera
from exmor.khepera.errors import UnsupportedCommand
from exmor.khepera.ports import open_port
from exmor.khepera.profiles import EPUCK
from exmor.khepera.twin.device import TwinDevice
from exmor.khepera.twin.factory import make_twin
from exmor.khepera.twin.faults import FaultPlan
from exmor.khepera.twin.world_file import load_world
from tests.conftest import TEST_WORLDS, twin_on_pty
from tests.khepera import transcript

LEFT_WALL = TEST_WORLDS / "epuck_left_wall.toml"
LEFT_WALL_N = b"n,0,0,0,0,6,158,58,0\r\n"
"""N beside the left wall, in the e-puck's numbering (ps0 front right, clockwise): ps5
(left 90 degrees) sees the wall head-on at 40 mm and reads the table's 158; ps6 (left
front) and ps4 (left rear) see it slantwise."""


def epuck_device(world: str = "big_empty.toml", **kwargs) -> TwinDevice:
    robot = make_twin(load_world(TEST_WORLDS / world), noise=False, profile=EPUCK)
    kwargs.setdefault("baud", 0)
    kwargs.setdefault("processing_delay", 0.0)
    return TwinDevice(robot, **kwargs)


def replies(device: TwinDevice, command: bytes, t: float = 0.0) -> bytes:
    return b"".join(data for _, data in device.receive(command, t))


# -- the device, byte for byte --------------------------------------------------------

@pytest.mark.parametrize("terminator", [b"\r", b"\n", b"\r\n"], ids=["CR", "LF", "CRLF"])
def test_transcript_of_the_epuck_twin(terminator):
    device = epuck_device()
    t = 0.0
    for step in transcript.load("epuck_server.txt"):
        t += step.wait_before
        got = replies(device, step.command.encode() + terminator, t)
        assert got.decode() == "".join(r + "\r\n" for r in step.replies), step.command


def test_proximity_answers_in_the_epucks_numbering():
    assert replies(epuck_device("epuck_left_wall.toml"), b"N\r") == LEFT_WALL_N


def test_the_leds_ring_body_and_front_and_what_s_switches_off():
    device = epuck_device()
    robot = device.robot
    ring, body, front = slice(0, 8), 8, 9
    for command, reply in ((b"L,3,1\r", b"l\r\n"), (b"B,1\r", b"b\r\n"), (b"F,2\r", b"f\r\n")):
        assert replies(device, command) == reply
    assert robot.leds[ring] == (False,) * 3 + (True,) + (False,) * 4
    assert robot.leds[body] and robot.leds[front]
    assert replies(device, b"L,8,2\r") == b"l\r\n"  # 8 (or any other number): all, toggled
    assert robot.leds[ring] == (True,) * 3 + (False,) + (True,) * 4
    assert replies(device, b"S\r") == b"s\r\n"
    assert robot.leds == (False,) * 8 + (True, True)  # S: the ring only


def test_the_banner_on_reset_and_what_a_reset_clears():
    device = epuck_device(faults=FaultPlan())
    assert device.banner_output(0.0) == [(0.0, epuck_protocol.BANNER)]
    replies(device, b"D,300,300\r")
    replies(device, b"P,7,8\r")
    device.faults.reset_next()
    assert replies(device, b"Q\r", 1.0) == (
        b'\x0c\x07WELCOME to the SerCom protocol on e-Puck\r\n'
        b'the EPFL education robot type "H" for help\r\n')
    assert replies(device, b"Q\r", 2.0) == b"q,0,0\r\n"  # stopped and cleared
    assert replies(device, b"E\r", 2.0) == b"e,0,0\r\n"


def test_each_exchange_costs_its_wire_time_at_115200_8n1():
    device = epuck_device(baud=None, processing_delay=0.001)
    assert device.baud == 115200
    (ready, reply), = device.receive(b"Q\r", 0.0)
    assert reply == b"q,0,0\r\n"
    # 2 characters in, 7 out, 10 bits each (a start bit, 8 data bits, 1 stop bit)
    assert ready == pytest.approx((2 + 7) * 10 / 115200 + 0.001)


def test_the_hosts_baud_rate_does_not_reach_an_epuck():
    # Bluetooth SPP or USB: whatever rate the host's port is set to, the robot answers.
    device = epuck_device(baud=None)
    assert [data for _, data in device.receive(b"C\r", 0.0, host_baud=9600)] == [b"c,3\r\n"]


def test_the_firmware_answers_each_letter_of_the_robots_table():
    device = epuck_device()
    assert set(device.firmware.handlers) == set(epuck_protocol.EPUCK.commands)
    # The robot takes a D beyond its limit (and clamps it); ExmoR never sends one.
    assert replies(device, b"D,1100,0\r") == b"d\r\n"
    with pytest.raises(ValueError, match="outside -1000..1000"):
        epuck_protocol.EPUCK.encode_command("D", 1100, 0)


def test_the_robot_has_no_position_mode():
    robot = epuck_device().robot
    with pytest.raises(ValueError, match="no position mode"):
        robot.set_position_target(100, 100)


# -- the driver with profile=EPUCK on simulated time ----------------------------------

@pytest.fixture
def epuck():
    """A driver for an e-puck on the e-puck twin (noise off), through a ksim:// URL."""
    def make(world=TEST_WORLDS / "big_empty.toml", baud=115200) -> Khepera:
        port = open_port(f"ksim://?robot=epuck&world={world}&noise=0", baud=baud,
                         timeout=0.2)
        return Khepera(port, timeout=0.2, profile=EPUCK)
    return make


def test_the_driver_reads_the_two_version_lines(epuck):
    with epuck() as robot:
        assert robot.version() == ("Version 1.2.2 August 2008 GCtronic", "HW version: FFF7")


def test_the_counters_advance_at_the_speed_in_steps_per_second(epuck):
    with epuck(baud=9600) as robot:  # the port's rate does not matter to an e-puck
        assert robot.port.device.baud == 115200
        robot.set_position(0, 0)
        robot.set_speed(400, -400)
        assert robot.speed() == (400, -400)
        robot.port.clock.sleep(2.0)
        left, right = robot.position()
        log = robot.port.device.transcript
    set_at = next(e.time for e in log if e.command == b"D,400,-400")
    read_at = next(e.time for e in log if e.command == b"Q")
    steps = math.floor(400 * (read_at - set_at) + 0.5)
    assert (left, right) == (steps, -steps) and 800 <= steps <= 810


def test_the_twin_moves_as_far_as_the_steps_say(epuck):
    with epuck() as robot:
        twin = robot.port.robot
        x0, y0, _ = twin.pose
        robot.set_position(0, 0)
        robot.set_speed(500, 500)
        robot.port.clock.sleep(1.0)
        robot.set_speed(0, 0)
        left, right = robot.position()
        x1, y1, _ = twin.pose
    assert left == right
    assert math.hypot(x1 - x0, y1 - y0) == pytest.approx(left * EPUCK.units.mm_per_pulse,
                                                         abs=0.2)


def test_counters_that_wrap_on_the_robot_run_on_in_the_driver(epuck):
    with epuck() as robot:
        robot.set_position(32000, -32000)
        robot.set_speed(1000, -1000)
        robot.port.clock.sleep(2.0)
        left, right = robot.position()
        raw = robot.port.device.transcript[-1].reply
    assert raw.startswith(b"q,-") and b",3" in raw  # the robot's own counters wrapped
    raw_left, raw_right = (int(v) for v in raw.strip().split(b",")[1:])
    assert (left, right) == (raw_left + 2**16, raw_right - 2**16)
    assert left > 34000 and right < -34000


def test_proximity_comes_in_exmors_order_the_sensor_facing_the_wall_highest(epuck):
    with epuck(LEFT_WALL) as robot:
        readings = robot.proximity()
        raw = robot.port.device.transcript[-1].reply
    assert raw == LEFT_WALL_N
    assert readings[0] == 158 == max(readings)  # ExmoR's sensor 0: left 90 degrees
    assert readings == (158, 58, 0, 0, 0, 0, 0, 6)


def test_move_to_is_refused_before_anything_is_sent(epuck):
    with epuck() as robot:
        sent = robot.port.device.faults.commands_seen
        with pytest.raises(UnsupportedCommand, match="e-puck has no command to move the wheels"):
            robot.move_to(100, 100)
        assert robot.port.device.faults.commands_seen == sent


def test_a_reset_on_the_way_is_seen_and_the_command_asked_again(epuck):
    with epuck() as robot:
        robot.set_position(5, 5)
        robot.port.faults.reset_next()
        assert robot.position() == (0, 0)
        assert robot.resets == 1


def test_closing_the_driver_stops_the_motors(epuck):
    with epuck() as robot:
        robot.set_speed(300, 300)
        port = robot.port
    assert port.device.transcript[-1].command == b"D,0,0"
    assert port.robot.speeds() == (0, 0)


# -- a real pseudo-terminal, a client that is not ours ---------------------------------

def _ask(port: serial.Serial, command: bytes, lines: int = 1) -> bytes:
    port.write(command)
    return b"".join(port.read_until(b"\r\n") for _ in range(lines))


def _read_banner(path: str) -> bytes:
    """The banner, read the plain way: pyserial empties its input when it opens a port,
    and the banner may be there already."""
    fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
    try:
        got, deadline = b"", time.monotonic() + 5
        while not got.endswith(b"help\r\n") and time.monotonic() < deadline:
            if select.select([fd], [], [], 0.1)[0]:
                got += os.read(fd, 256)
        return got
    finally:
        os.close(fd)


def test_exmor_twin_serves_an_epuck_to_any_serial_client():
    with twin_on_pty("--robot", "epuck", "--world", str(LEFT_WALL), "--baud", "115200",
                     "--banner") as (_, path):
        assert _read_banner(path) == epuck_protocol.BANNER
        with serial.Serial(path, 115200, timeout=5) as port:
            assert _ask(port, b"V\r", lines=2) == (b"v,Version 1.2.2 August 2008 GCtronic\r\n"
                                                  b"HW version: FFF7\r\n")
            assert _ask(port, b"N\r") == LEFT_WALL_N
            assert _ask(port, b"P,0,0\r") == b"p\r\n"
            assert _ask(port, b"D,500,-500\r") == b"d\r\n"
            time.sleep(0.4)
            left, right = (int(v) for v in _ask(port, b"Q\r").strip().split(b",")[1:])
            assert right == -left and left >= 500 * 0.4 * 0.9
            assert _ask(port, b"S\r") == b"s\r\n"
            assert _ask(port, b"G\r") == b"z,Command not found\r\n"


def test_the_driver_drives_the_epuck_twin_on_a_pty():
    with twin_on_pty("--robot", "epuck", "--world", str(LEFT_WALL), "--baud", "115200") as (
            _, path):
        with Khepera(open_port(path, baud=115200, timeout=2.0), timeout=2.0,
                     profile=EPUCK) as robot:
            assert robot.proximity()[0] == 158
            robot.set_position(0, 0)
            robot.set_speed(200, 200)
            time.sleep(0.3)
            left, right = robot.position()
            assert left == right and left >= 200 * 0.3 * 0.9
            with pytest.raises(UnsupportedCommand):
                robot.set_profile(20, 64, 20, 64)


def test_a_garbled_version_is_seen_and_asked_again(epuck):
    # Any printable character may stand in V's text: the twin garbles with bytes that are
    # not ASCII, in the first line (the one a client checks).
    with epuck() as robot:
        robot.port.faults.garble_next()
        assert robot.version() == ("Version 1.2.2 August 2008 GCtronic", "HW version: FFF7")
        assert robot.retried == 1
