"""The twin's device side against literal transcripts, framings and wire timing."""

import pytest

from exmor.khepera.twin.device import TwinDevice
from exmor.khepera.twin.robot import SimRobot
from exmor.khepera.twin.world_file import load_world
from tests.conftest import TEST_WORLDS
from tests.khepera import transcript


def make_device(**kwargs) -> TwinDevice:
    world = load_world(TEST_WORLDS / "big_empty.toml")
    robot = SimRobot(world, seed=0, wheel_noise=0.0, ir_noise=False, ambient_noise=0.0)
    kwargs.setdefault("baud", 0)
    kwargs.setdefault("processing_delay", 0.0)
    return TwinDevice(robot, **kwargs)


TERMINATORS = {"LF": b"\n", "CR": b"\r", "CRLF": b"\r\n", "LF+NUL": b"\n\0"}


@pytest.mark.parametrize("terminator", TERMINATORS.values(), ids=TERMINATORS.keys())
@pytest.mark.parametrize("name", ["server_basics.txt", "server_errors.txt"])
def test_transcript_server_side(name, terminator):
    device = make_device()
    t = 0.0
    for step in transcript.load(name):
        t += step.wait_before
        out = device.receive(step.command.encode() + terminator, t)
        got = [data.decode() for _, data in out]
        assert got == [r + "\r\n" for r in step.replies], step.command


def test_one_reply_per_command_even_when_bytes_arrive_in_pieces():
    device = make_device()
    out = device.receive(b"G,1", 0.0) + device.receive(b"2,3\nH", 0.0) + device.receive(b"\r\n", 0.0)
    assert [d for _, d in out] == [b"g\r\n", b"h,12,3\r\n"]


def test_empty_lines_and_nul_bytes_are_ignored():
    device = make_device()
    out = device.receive(b"\n\r\n\0\0\r\nB\n\0\n", 0.0)
    assert [d for _, d in out] == [b"b,5.02,5.01\r\n"]


def test_error_reply_is_configurable():
    device = make_device(error_reply=b"Command not found")
    assert [d for _, d in device.receive(b"Q\n", 0.0)] == [b"Command not found\r\n"]


def test_an_endless_line_is_refused_without_growing():
    device = make_device()
    out = device.receive(b"N" * 10_000 + b"\n", 0.0)
    assert [d for _, d in out] == [b"z,Protocol error\r\n"]


def test_each_exchange_costs_its_wire_time_at_the_baud_rate():
    device = make_device(baud=9600, processing_delay=0.001)
    (ready, reply), = device.receive(b"H\n", 0.0)
    assert reply == b"h,0,0\r\n"
    # 2 characters in, 7 out, 11 bits each at 9600 baud, plus 1 ms to process
    assert ready == pytest.approx((2 + 7) * 11 / 9600 + 0.001)


def test_commands_sent_back_to_back_are_answered_in_turn():
    device = make_device(baud=9600, processing_delay=0.0)
    out = device.receive(b"H\nH\n", 0.0)
    (t1, _), (t2, _) = out
    assert t2 == pytest.approx(t1 + 7 * 11 / 9600)


def test_the_transcript_records_commands_and_replies():
    device = make_device()
    device.receive(b"D,3,3\nX\n", 0.0)
    assert [(e.command, e.reply) for e in device.transcript] == [
        (b"D,3,3", b"d\r\n"), (b"X", b"z,Protocol error\r\n")]


def test_a_wrong_baud_rate_gives_noise_and_moves_nothing():
    device = make_device(baud=38400)
    out = device.receive(b"D,20,20\n", 0.0, host_baud=9600)
    assert out and not out[0][1].startswith(b"d")
    device.robot.advance_to(1.0)
    assert device.robot.counters() == (0, 0)


def test_a_khepera_ii_twin_answers_the_khepera_transcript_in_its_own_units():
    """The same protocol, literally: the Khepera II's twin answers server_basics.txt as the
    Khepera I's does; what differs is how far a pulse takes it (0.08 mm, not 1/12)."""
    from exmor.khepera.profiles import KHEPERA_2
    world = load_world(TEST_WORLDS / "big_empty.toml")
    robot = SimRobot(world, seed=0, wheel_noise=0.0, ir_noise=False, ambient_noise=0.0,
                     profile=KHEPERA_2)
    device = TwinDevice(robot, baud=0, processing_delay=0.0)
    t = 0.0
    for step in transcript.load("server_basics.txt"):
        t += step.wait_before
        got = [data.decode() for _, data in device.receive(step.command.encode() + b"\n", t)]
        assert got == [r + "\r\n" for r in step.replies], step.command
    start = robot.pose
    device.receive(b"D,10,10\n", t)
    device.receive(b"D,0,0\n", t + 1.0)
    moved = ((robot.pose[0] - start[0]) ** 2 + (robot.pose[1] - start[1]) ** 2) ** 0.5
    assert moved == pytest.approx(80.0, abs=0.01)  # 10 units x 8 mm/s for 1 s
