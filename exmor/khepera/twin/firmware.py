"""What each robot's firmware does with a command line, in front of a `SimRobot`.

The device (device.py) frames lines, keeps the wire's timing and injects faults; the
firmware of the robot the twin's profile describes turns one line into one reply: its
command table parses the line, a handler per letter (a dict built once) acts on the robot
and writes the reply. A Khepera I or II answers its own commands, an e-puck GCtronic's
ASCII sercom: other letters, 16-bit step counters that wrap, its sensors in its own
numbering, a two-line version, `z,Command not found` for anything else.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from exmor.khepera import epuck_protocol
from exmor.khepera.protocol import KHEPERA, CommandTable

Handler = Callable[[tuple[int, ...]], bytes]
"""One letter's work: the command's arguments in, the reply's bytes (CR LF ended) out."""

KHEPERA_ERROR_REPLY = b"z,Protocol error"
KHEPERA_BANNER = b"\r\nExmoR Khepera twin\r\nBIOS version 5.02, protocol 5.01\r\n"
KHEPERA_VERSIONS = ("5.02", "5.01")

EPUCK_VERSION_REPLY = b"v,Version 1.2.2 August 2008 GCtronic\r\nHW version: FFF7\r\n"
"""What an e-puck1 answers to V: the firmware's line, then its hardware version (read
from its EEPROM; FFF7 is that of GCtronic's EEPROM image)."""

EPUCK_SELECTOR = 3
"""The selector position that starts the e-puck1's sercom over Bluetooth."""

_REPLY_END = b"\r\n"

KHEPERA_GARBLE = b"!#$%&*+/:;<=>?@[]^_{|}~"
"""Punctuation: a Khepera's replies hold letters, digits, commas, dots and minus signs."""

EPUCK_GARBLE = bytes(range(0x80, 0x100))
"""Not ASCII: an e-puck's version line may hold any printable character."""


@dataclass(frozen=True)
class Firmware:
    """One robot model's command interpreter, bound to one simulated robot."""

    table: CommandTable
    parse: Callable[[bytes], tuple[str, tuple[int, ...]]]  # a line -> letter, arguments;
    # CommandError when the robot refuses it
    handlers: dict[str, Handler]
    error_reply: bytes  # without its CR LF
    banner: bytes  # sent on power-up and reset
    reset: Callable[[], None]  # what a reset does to the robot
    garble_bytes: bytes  # bytes no reply of this robot holds: a garble of them is seen


def firmware_for(robot, versions: tuple[str, str] | None = None) -> Firmware:
    """The firmware of the robot `robot.profile` describes (`versions`: a Khepera's B)."""
    table = robot.profile.commands
    if table is KHEPERA:
        return khepera_firmware(robot, versions or KHEPERA_VERSIONS)
    if table is epuck_protocol.EPUCK:
        return epuck_firmware(robot)
    raise ValueError(f"the twin has no firmware for the {table.robot} command set")


def _act(method: Callable[..., object], letter: str) -> Handler:
    """A command that only acts: its reply is its letter."""
    reply = CommandTable.encode_reply(letter)

    def handle(args: tuple[int, ...]) -> bytes:
        method(*args)
        return reply
    return handle


def _read(method: Callable[[], tuple], letter: str) -> Handler:
    """A command that answers values and takes no arguments."""
    encode = CommandTable.encode_reply

    def handle(args: tuple[int, ...]) -> bytes:
        return encode(letter, method())
    return handle


def _constant(reply: bytes) -> Handler:
    return lambda args: reply


# -- the Khepera I and II ------------------------------------------------------------

def khepera_firmware(robot, versions: tuple[str, str]) -> Firmware:
    """A Khepera's BIOS: the commands of protocol.KHEPERA, its sensors in ExmoR's order."""
    r = robot

    def analog(args: tuple[int, ...]) -> bytes:
        return CommandTable.encode_reply("I", (r.analog(args[0]),))

    def reset() -> None:
        """Motors stop, counters and settings back to their power-up values."""
        r.set_speed(0, 0)
        r.set_counters(0, 0)
        r.set_profile(20, 64, 20, 64)
        r.set_speed_pid(3800, 800, 100)
        r.set_position_pid(3000, 20, 4000)
        for led in range(len(r.leds)):
            r.set_led(led, 0)

    handlers = {
        "A": _act(r.set_speed_pid, "A"),
        "B": _constant(CommandTable.encode_reply("B", versions)),
        "C": _act(r.set_position_target, "C"),
        "D": _act(r.set_speed, "D"),
        "E": _read(r.speeds, "E"),
        "F": _act(r.set_position_pid, "F"),
        "G": _act(r.set_counters, "G"),
        "H": _read(r.counters, "H"),
        "I": analog,
        "J": _act(r.set_profile, "J"),
        "K": _read(r.motion_status, "K"),
        "L": _act(r.set_led, "L"),
        "N": _read(r.proximity, "N"),
        "O": _read(r.ambient, "O"),
    }
    return Firmware(KHEPERA, KHEPERA.parse_command, handlers, KHEPERA_ERROR_REPLY,
                    KHEPERA_BANNER, reset, KHEPERA_GARBLE)


# -- the e-puck (GCtronic's advanced sercom, ASCII) ------------------------------------

_KEEP_CASE = (ord("b"), ord("g"))
"""The firmware upper-cases a command's letter except these two (battery and gyro are
commands of their own)."""


def epuck_firmware(robot) -> Firmware:
    """An e-puck1's sercom: speeds in steps per second (clamped to the profile's limit, E
    repeating them as sent), 16-bit step counters, sensors in the e-puck's numbering."""
    r = robot
    profile = r.profile
    table = epuck_protocol.EPUCK
    leds = profile.leds
    ring = [i for i, name in enumerate(leds) if name.startswith("ring")]
    body, front = leds.index("body LED"), leds.index("front LED")
    sent = [0, 0]  # the speeds of the last D as sent: what E answers (S leaves them)
    modulus = profile.counter_modulus
    in_reply_order = profile.in_reply_order
    encode = CommandTable.encode_reply

    def parse(line: bytes) -> tuple[str, tuple[int, ...]]:
        if line[:1].islower() and line[0] not in _KEEP_CASE:
            line = line[:1].upper() + line[1:]
        return table.parse_command(line)

    def set_speed(args: tuple[int, ...]) -> bytes:
        sent[:] = args
        r.set_speed(*args)  # clamped to the profile's limit by the wheels
        return b"d" + _REPLY_END

    def ring_led(args: tuple[int, ...]) -> bytes:
        led, state = args
        for i in ([ring[led]] if 0 <= led < len(ring) else ring):  # any other number: all
            r.set_led(i, state)
        return b"l" + _REPLY_END

    def one_led(index: int, letter: str) -> Handler:
        return _act(lambda state: r.set_led(index, state), letter)

    def counters(args: tuple[int, ...]) -> bytes:
        values = r.counters()
        if modulus is not None:  # the e-puck1's counters are 16-bit signed ints
            half = modulus // 2
            values = tuple((v + half) % modulus - half for v in values)
        return encode("Q", values)

    def stop(args: tuple[int, ...]) -> bytes:
        r.set_speed(0, 0)
        for i in ring:
            r.set_led(i, 0)
        return b"s" + _REPLY_END

    def reset() -> None:
        """A restart: motors stop, counters clear, every LED off, E forgets its speeds."""
        sent[:] = (0, 0)
        r.set_speed(0, 0)
        r.set_counters(0, 0)
        for led in range(len(leds)):
            r.set_led(led, 0)

    handlers = {
        "B": one_led(body, "B"),
        "C": _constant(encode("C", (EPUCK_SELECTOR,))),
        "D": set_speed,
        "E": lambda args: encode("E", tuple(sent)),
        "F": one_led(front, "F"),
        "L": ring_led,
        "N": lambda args: encode("N", in_reply_order(r.proximity())),
        "O": lambda args: encode("O", in_reply_order(r.ambient())),
        "P": _act(r.set_counters, "P"),
        "Q": counters,
        "S": stop,
        "V": _constant(EPUCK_VERSION_REPLY),
    }
    return Firmware(table, parse, handlers, epuck_protocol.ERROR_REPLY, epuck_protocol.BANNER,
                    reset, EPUCK_GARBLE)
