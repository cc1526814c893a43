"""The driver with the e-puck's profile against literal e-puck text (no twin involved).

The e-puck speaks GCtronic's ASCII sercom: the Khepera's framing with other letters. The
driver must send the e-puck's letters, read its replies (V on two lines, 12-bit values),
give the sensors in ExmoR's order, see its 16-bit counters run on where they wrap, spot
its banner as a restart, and refuse what it cannot do before anything is sent.
"""

import pytest

from exmor.khepera.driver import Khepera
from exmor.khepera.epuck_protocol import BANNER
from exmor.khepera.errors import ProtocolError, UnsupportedCommand
from exmor.khepera.profiles import EPUCK
from tests.khepera import transcript
from tests.khepera.scripted_port import ScriptedPort


def epuck(script) -> tuple[Khepera, ScriptedPort]:
    port = ScriptedPort(script)
    return Khepera(port, profile=EPUCK), port


def test_the_epuck_transcript_drives_through_the_public_methods():
    steps = transcript.load("epuck_client.txt")
    script = [(s.command.encode() + b"\n", [r.encode() + b"\r\n" for r in s.replies])
              for s in steps]
    robot, port = epuck(script)
    got = []
    for step, call in zip(steps, (robot.version, lambda: robot.set_position(0, 0),
                                  robot.proximity, robot.ambient,
                                  lambda: robot.set_speed(500, -500), robot.speed,
                                  robot.position, lambda: robot.set_led(8, 1), robot.stop)):
        port.clock.sleep(step.wait_before)
        got.append(call())
    assert port.script == []
    assert got[0] == ("Version 1.2.2 August 2008 GCtronic", "HW version: FFF7")
    # The e-puck numbers its sensors from the front right, clockwise (ps0..ps7); ExmoR's
    # order starts at the left 90° sensor: ps5, ps6, ps7, ps0, ps1, ps2, ps3, ps4.
    assert got[2] == (0, 17, 240, 35, 120, 4095, 3010, 8)
    assert got[3] == (3799, 3806, 3812, 3820, 3801, 3790, 3811, 3835)
    assert got[5] == (500, -500) and got[6] == (400, -400)
    assert robot.link_counts()["stray"] == 0


def test_counters_that_wrap_at_16_bits_run_on():
    robot, port = epuck([(b"P,32000,-32000\n", [b"p\r\n"]),
                         (b"D,1000,-1000\n", [b"d\r\n"]),
                         (b"Q\n", [b"q,-32536,32536\r\n"]),  # 33000 and -33000, wrapped
                         (b"Q\n", [b"q,-32036,32036\r\n"])])
    robot.set_position(32000, -32000)
    robot.set_speed(1000, -1000)
    port.clock.sleep(1.0)
    assert robot.position() == (33000, -33000)
    port.clock.sleep(0.5)
    assert robot.position() == (33500, -33500)
    assert robot.retried == 0


def test_what_an_epuck_cannot_do_is_refused_before_anything_is_sent():
    robot, port = epuck([])
    with pytest.raises(UnsupportedCommand, match="e-puck has no command to move the wheels "
                                                 "to a position; drive with set_speed"):
        robot.move_to(100, 100)
    for refused in (robot.motion_status, lambda: robot.set_profile(20, 64, 20, 64),
                    lambda: robot.analog(0), lambda: robot.set_speed_pid(1, 2, 3)):
        with pytest.raises(UnsupportedCommand):
            refused()
    with pytest.raises(ValueError, match="D: left=1001 is outside -1000..1000"):
        robot.set_speed(1001, 0)
    assert port.written == []


def test_the_epuck_banner_in_place_of_a_reply_is_a_restart():
    robot, port = epuck([(b"Q\n", [BANNER]), (b"Q\n", [b"q,0,0\r\n"])])
    assert robot.position() == (0, 0)
    assert robot.resets == 1


def test_a_refused_command_ends_the_attempt_with_the_robots_words():
    robot, port = epuck([(b"S\n", [b"z,Command not found\r\n"])] * 3)
    with pytest.raises(ProtocolError, match="Command not found"):
        robot.command("S")
    assert len(port.written) == 3  # asked again, as for any refused reply


def test_a_khepera_reply_is_not_an_epuck_reading():
    # a 12-bit value is fine; the Khepera's 'h' reply to a counter read is not a 'q' reply
    robot, port = epuck([(b"N\n", [b"n,4095,0,0,0,0,0,0,0\r\n"]),
                         (b"Q\n", [b"h,5,5\r\n", b"q,5,5\r\n"])])
    assert max(robot.proximity()) == 4095
    assert robot.position() == (5, 5)
    assert robot.stray == 1
