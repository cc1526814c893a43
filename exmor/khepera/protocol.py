"""The Khepera I serial protocol as data: encode commands, parse replies. No I/O.

A command is one upper-case letter, optional comma-separated decimal integers, and a
terminator. The reply is the letter in lower case, comma-separated values, CR LF. Both
the driver (client side) and the twin (server side) use this table, so the literal
transcripts in the tests pin it from outside. Each reply's shape (field count and the
range each value can take on a Khepera I) is part of the table: a line outside it cannot
be the robot's answer, so the driver never takes it as data.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from exmor.khepera.errors import ProtocolError

INT32 = (-(2**31), 2**31 - 1)
UINT16 = (0, 65535)
SPEED = (-127, 127)  # pulses per 10 ms, the wheel controller's range
TEN_BIT = (0, 1023)  # the A/D converter: proximity, ambient light, analog inputs
FLAG = (0, 1)
VERSION = re.compile(r"[0-9A-Za-z.-]{1,16}\Z")
"""A version field of `b`: the BIOS prints numbers like 5.02; no spaces, commas or
punctuation (a garbled field is refused, not shown as a version)."""


@dataclass(frozen=True)
class CommandSpec:
    """One command letter: its arguments and the shape of its reply."""

    letter: str
    meaning: str
    args: tuple[str, ...] = ()
    ranges: tuple[tuple[int, int], ...] = ()
    reply_fields: int = 0
    reply_is_text: bool = False  # `b` answers version strings, all others integers
    reply_ranges: tuple[tuple[int, int], ...] = ()  # one (lo, hi) per integer field

    def check_args(self, values: tuple[int, ...]) -> None:
        """Raise ValueError unless `values` fit this command's arguments."""
        if len(values) != len(self.args):
            raise ValueError(
                f"{self.letter} takes {len(self.args)} argument(s) "
                f"({', '.join(self.args) or 'none'}), got {len(values)}"
            )
        for name, (lo, hi), v in zip(self.args, self.ranges, values):
            if isinstance(v, bool) or not isinstance(v, int):
                raise ValueError(f"{self.letter}: {name} must be an integer, got {v!r}")
            if not lo <= v <= hi:
                raise ValueError(f"{self.letter}: {name}={v} is outside {lo}..{hi}")


def _spec(letter: str, meaning: str, args: str = "", ranges=(), reply=(),
          text_fields: int = 0) -> CommandSpec:
    names = tuple(a for a in args.split(",") if a)
    if text_fields:
        return CommandSpec(letter, meaning, names, tuple(ranges), text_fields, True)
    return CommandSpec(letter, meaning, names, tuple(ranges), len(reply), False, tuple(reply))


COMMANDS: dict[str, CommandSpec] = {
    s.letter: s
    for s in (
        _spec("A", "set the speed PID gains", "kp,ki,kd", (UINT16,) * 3),
        _spec("B", "read the BIOS and protocol versions", text_fields=2),
        _spec("C", "move the wheels to absolute positions (pulses)", "left,right", (INT32,) * 2),
        _spec("D", "set the wheel speeds (pulses per 10 ms)", "left,right", (SPEED,) * 2),
        _spec("E", "read the wheel speeds (pulses per 10 ms)", reply=(SPEED,) * 2),
        _spec("F", "set the position PID gains", "kp,ki,kd", (UINT16,) * 3),
        _spec("G", "preset the position counters (pulses)", "left,right", (INT32,) * 2),
        _spec("H", "read the position counters (pulses)", reply=(INT32,) * 2),
        _spec("I", "read an A/D channel (0..1023)", "channel", ((0, 15),), reply=(TEN_BIT,)),
        _spec("J", "set the position-mode speed and acceleration profile",
              "max_left,acc_left,max_right,acc_right", ((0, 127), (0, 255)) * 2),
        _spec("K", "read the motion controller status", reply=(FLAG, FLAG, INT32) * 2),
        _spec("L", "switch an LED (0 off, 1 on, 2 toggle)", "led,action", ((0, 1), (0, 2))),
        _spec("N", "read the eight proximity values (0..1023)", reply=(TEN_BIT,) * 8),
        _spec("O", "read the eight ambient light values (0..1023)", reply=(TEN_BIT,) * 8),
    )
}

REPLY_TERMINATOR = b"\r\n"

_DECIMAL = re.compile(r"-?[0-9]+\Z")


def _decimal(text: str) -> int:
    """A strict decimal integer: Python's int() would also take ' 5', '+5' and '5_0'."""
    if not _DECIMAL.match(text):
        raise ValueError(text)
    return int(text)


_CACHE_LIMIT = 4096
"""Entries each memo below keeps before it starts afresh: a control loop sends and
receives the same few lines over and over (N, O, H, D at a handful of speeds)."""

_encoded: dict[tuple, bytes] = {}
_parsed_commands: dict[bytes, tuple[str, tuple[int, ...]]] = {}


def _remember(memo: dict, key, value) -> None:
    if len(memo) >= _CACHE_LIMIT:
        memo.clear()
    memo[key] = value


def encode_command(letter: str, *args: int, terminator: bytes = b"\n") -> bytes:
    """The bytes to send for one command, e.g. `encode_command("D", 5, -5)` -> b"D,5,-5\\n"."""
    key = (letter, args, terminator)
    data = _encoded.get(key)
    # Only plain ints are remembered (True == 1 as a key, but a bool is refused).
    if data is not None and all(type(a) is int for a in args):
        return data
    data = _encode_command(letter, args, terminator)
    if all(type(a) is int for a in args):
        _remember(_encoded, key, data)
    return data


def _encode_command(letter: str, args: tuple, terminator: bytes) -> bytes:
    spec = COMMANDS.get(letter)
    if spec is None:
        raise ValueError(f"unknown Khepera command {letter!r}; known: {''.join(COMMANDS)}")
    spec.check_args(args)
    body = ",".join((letter, *(str(a) for a in args)))
    return body.encode("ascii") + terminator


def _reply_pattern(spec: CommandSpec) -> re.Pattern[bytes]:
    """The whole of a well-formed integer reply to `spec`, its values in group 1."""
    fields = rb"(?:,-?[0-9]+)" + b"{%d}" % spec.reply_fields
    return re.compile(re.escape(spec.letter.lower().encode("ascii")) + b"(" + fields
                      + rb")[\r\n]*\Z")


def _uniform_range(spec: CommandSpec) -> tuple[int, int] | None:
    ranges = set(spec.reply_ranges)
    return ranges.pop() if len(ranges) == 1 else None


_REPLY_SHAPES = {letter: (_reply_pattern(spec).match, _uniform_range(spec))
                 for letter, spec in COMMANDS.items() if not spec.reply_is_text}
"""Per integer reply: a matcher and the one range all its values share (None if they
differ). A line that matches and fits is the reply; any other gets the full check below,
which names what is wrong."""


def parse_reply(letter: str, line: bytes) -> tuple:
    """The values of the reply to command `letter`, from one received line.

    Raises ProtocolError (carrying the raw line) when the line is not a well-formed reply
    to that command: the letter, the field count, plain decimals, and each value within
    what a Khepera I can report (a caller must never take an unexpected line as data).
    """
    shape = _REPLY_SHAPES.get(letter)
    if shape is not None:
        match = shape[0](line)
        if match is not None:
            values = match.group(1)
            if not values:
                return ()
            numbers = tuple(map(int, values[1:].split(b",")))
            bounds = shape[1]
            if bounds is not None and bounds[0] <= min(numbers) and max(numbers) <= bounds[1]:
                return numbers
    return _parse_reply(letter, line)


def _parse_reply(letter: str, line: bytes) -> tuple:
    spec = COMMANDS[letter]
    text = line.rstrip(b"\r\n")
    try:
        decoded = text.decode("ascii")
    except UnicodeDecodeError:
        raise ProtocolError(f"reply to {letter} is not ASCII", line) from None
    fields = decoded.split(",")
    if fields[0] != letter.lower():
        raise ProtocolError(f"expected a reply starting with {letter.lower()!r}", line)
    values = fields[1:]
    if len(values) != spec.reply_fields:
        raise ProtocolError(
            f"reply to {letter} should carry {spec.reply_fields} value(s), got {len(values)}", line
        )
    if spec.reply_is_text:
        versions = tuple(v.strip() for v in values)
        if not all(versions):
            raise ProtocolError(f"reply to {letter} has an empty field", line)
        if not all(VERSION.match(v) for v in versions):
            raise ProtocolError(f"reply to {letter} should carry version numbers", line)
        return versions
    try:
        numbers = tuple(_decimal(v) for v in values)
    except ValueError:
        raise ProtocolError(f"reply to {letter} should carry integers", line) from None
    for i, (v, (lo, hi)) in enumerate(zip(numbers, spec.reply_ranges)):
        if not lo <= v <= hi:
            raise ProtocolError(
                f"reply to {letter}: value {i + 1} is {v}, outside {lo}..{hi}", line)
    return numbers


def is_reply(letter: str, line: bytes) -> bool:
    """Whether `line` is a well-formed reply to `letter` (the non-raising parse_reply)."""
    try:
        parse_reply(letter, line)
    except ProtocolError:
        return False
    return True


def reply_letter_matches(letter: str, line: bytes) -> bool:
    """Whether `line` starts as a reply to `letter` does (used to spot stale lines)."""
    lower = letter.lower().encode("ascii")
    return line[:1] == lower and (len(line) == 1 or line[1:2] in (b",", b"\r", b"\n"))


# --- server side: what the twin needs ------------------------------------------------


class CommandError(ValueError):
    """A received command line that the robot would refuse."""


def parse_command(line: bytes) -> tuple[str, tuple[int, ...]]:
    """Split one received command line (terminator removed) into letter and arguments."""
    parsed = _parsed_commands.get(line)
    if parsed is None:
        parsed = _parse_command(line)
        _remember(_parsed_commands, line, parsed)
    return parsed


def _parse_command(line: bytes) -> tuple[str, tuple[int, ...]]:
    try:
        text = line.decode("ascii")
    except UnicodeDecodeError:
        raise CommandError("command is not ASCII") from None
    fields = text.split(",")
    letter = fields[0]
    spec = COMMANDS.get(letter)
    if spec is None:
        raise CommandError(f"unknown command {letter!r}")
    try:
        args = tuple(_decimal(f) for f in fields[1:])
    except ValueError:
        raise CommandError(f"{letter}: arguments must be decimal integers") from None
    try:
        spec.check_args(args)
    except ValueError as exc:
        raise CommandError(str(exc)) from None
    return letter, args


def encode_reply(letter: str, values: tuple = ()) -> bytes:
    """The reply line the robot sends for `letter`, e.g. b"d\\r\\n" or b"h,12,-3\\r\\n"."""
    if not values:
        return letter.lower().encode("ascii") + REPLY_TERMINATOR
    return (letter.lower() + "," + ",".join(map(str, values))).encode("ascii") + REPLY_TERMINATOR
