"""The pure codec: every command encodes as the robot expects, every reply parses or fails loudly."""

import pytest

from exmor.khepera import protocol
from exmor.khepera.errors import ProtocolError


def test_every_command_of_the_facts_sheet_is_known():
    assert set(protocol.COMMANDS) == set("ABCDEFGHIJKLNO")


@pytest.mark.parametrize(
    "letter,args,wire",
    [
        ("A", (3800, 800, 100), b"A,3800,800,100\n"),
        ("B", (), b"B\n"),
        ("C", (-300, 4000), b"C,-300,4000\n"),
        ("D", (127, -127), b"D,127,-127\n"),
        ("E", (), b"E\n"),
        ("F", (3000, 20, 4000), b"F,3000,20,4000\n"),
        ("G", (0, 0), b"G,0,0\n"),
        ("H", (), b"H\n"),
        ("I", (3,), b"I,3\n"),
        ("J", (20, 64, 20, 64), b"J,20,64,20,64\n"),
        ("K", (), b"K\n"),
        ("L", (1, 2), b"L,1,2\n"),
        ("N", (), b"N\n"),
        ("O", (), b"O\n"),
    ],
)
def test_encode(letter, args, wire):
    assert protocol.encode_command(letter, *args) == wire


def test_encode_with_cr_terminator():
    assert protocol.encode_command("N", terminator=b"\r") == b"N\r"


@pytest.mark.parametrize(
    "letter,args,message",
    [
        ("D", (128, 0), "D: left=128 is outside -127..127"),
        ("D", (1,), "D takes 2 argument(s) (left, right), got 1"),
        ("D", (1.5, 0), "D: left must be an integer, got 1.5"),
        ("L", (2, 0), "L: led=2 is outside 0..1"),
        ("Q", (), "unknown Khepera command 'Q'; known: ABCDEFGHIJKLNO"),
    ],
)
def test_encode_refuses_bad_arguments(letter, args, message):
    with pytest.raises(ValueError) as err:
        protocol.encode_command(letter, *args)
    assert str(err.value) == message


@pytest.mark.parametrize(
    "letter,line,values",
    [
        ("D", b"d\r\n", ()),
        ("B", b"b,5.02,5.01\r\n", ("5.02", "5.01")),
        ("H", b"h,-12,2147483647\r\n", (-12, 2147483647)),
        ("N", b"n,0,1,2,3,4,5,6,1023\r\n", (0, 1, 2, 3, 4, 5, 6, 1023)),
        ("K", b"k,1,0,0,0,1,-5\n", (1, 0, 0, 0, 1, -5)),
    ],
)
def test_parse_reply(letter, line, values):
    assert protocol.parse_reply(letter, line) == values


@pytest.mark.parametrize(
    "letter,line,reason",
    [
        ("N", b"h,1,2\r\n", "expected a reply starting with 'n'"),
        ("N", b"n,1,2,3\r\n", "reply to N should carry 8 value(s), got 3"),
        ("H", b"h,1,x\r\n", "reply to H should carry integers"),
        ("H", b"h,1,+2\r\n", "reply to H should carry integers"),
        ("H", b"h,1, 2\r\n", "reply to H should carry integers"),
        ("H", b"h,1,2_0\r\n", "reply to H should carry integers"),
        ("D", b"z,Protocol error\r\n", "expected a reply starting with 'd'"),
        ("E", b"e,\xff,1\r\n", "reply to E is not ASCII"),
        ("B", b"b,5.02,\r\n", "reply to B has an empty field"),
    ],
)
def test_parse_reply_refuses_what_is_not_a_reply(letter, line, reason):
    with pytest.raises(ProtocolError) as err:
        protocol.parse_reply(letter, line)
    assert err.value.raw == line
    assert str(err.value).startswith(reason)


def test_server_side_parse_and_encode():
    assert protocol.parse_command(b"D,-5,7") == ("D", (-5, 7))
    assert protocol.encode_reply("H", (1, -2)) == b"h,1,-2\r\n"
    for bad in (b"D,5", b"D,a,b", b"X", b"d,1,1", b"D,1,1,", b"\xff"):
        with pytest.raises(protocol.CommandError):
            protocol.parse_command(bad)
