"""Serial protocols as data: encode commands, parse replies, for each robot model. No I/O.

A command is one upper-case letter, optional comma-separated decimal integers, and a
terminator. The reply is the letter in lower case, comma-separated values, CR LF. The
Khepera I and II and the e-puck's ASCII sercom all work this way, but the letters mean
different things on each: a `CommandTable` per robot says what each letter takes and
answers, and the robot profile (exmor/khepera/profiles.py) picks the table. Both the
driver (client side) and the twin (server side) use it, so the literal transcripts in the
tests pin it from outside. Each reply's shape (field count and the range each value can
take on that robot) is part of the table: a line outside it cannot be the robot's answer,
so the driver never takes it as data.

The module-level functions are the Khepera table's (the default robot's).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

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
    reply_is_text: bool = False  # a version command answers text, all others integers
    reply_ranges: tuple[tuple[int, int], ...] = ()  # one (lo, hi) per integer field
    text_pattern: re.Pattern[str] = VERSION  # what each text field must match
    extra_lines: int = 0  # lines that follow the reply and belong to it (the e-puck's V)
    toggle: tuple[int, int] | None = None  # (argument, lowest value) that toggles: never resent
    accepts: tuple[tuple[int, int], ...] | None = None  # what the robot itself takes, where
    # wider than what ExmoR sends (`ranges`): the twin answers by this (an e-puck clamps D)

    def check_args(self, values: tuple[int, ...],
                   ranges: tuple[tuple[int, int], ...] | None = None) -> None:
        """Raise ValueError unless `values` fit this command's arguments (within `ranges`,
        by default those ExmoR sends)."""
        if len(values) != len(self.args):
            raise ValueError(
                f"{self.letter} takes {len(self.args)} argument(s) "
                f"({', '.join(self.args) or 'none'}), got {len(values)}"
            )
        for name, (lo, hi), v in zip(self.args, ranges or self.ranges, values):
            if isinstance(v, bool) or not isinstance(v, int):
                raise ValueError(f"{self.letter}: {name} must be an integer, got {v!r}")
            if not lo <= v <= hi:
                raise ValueError(f"{self.letter}: {name}={v} is outside {lo}..{hi}")

    def toggles(self, values: tuple[int, ...]) -> bool:
        """Whether sending `values` changes state each time (an LED toggle): not idempotent."""
        return self.toggle is not None and values[self.toggle[0]] >= self.toggle[1]


def spec(letter: str, meaning: str, args: str = "", ranges=(), reply=(),
         text_fields: int = 0, **more) -> CommandSpec:
    """A CommandSpec from a compact description: argument names as "a,b", reply ranges."""
    names = tuple(a for a in args.split(",") if a)
    if text_fields:
        return CommandSpec(letter, meaning, names, tuple(ranges), text_fields, True, **more)
    return CommandSpec(letter, meaning, names, tuple(ranges), len(reply), False, tuple(reply),
                       **more)


REPLY_TERMINATOR = b"\r\n"

_INT_ONLY = {int}

_DECIMAL = re.compile(r"-?[0-9]+\Z")


def _decimal(text: str) -> int:
    """A strict decimal integer: Python's int() would also take ' 5', '+5' and '5_0'."""
    if not _DECIMAL.match(text):
        raise ValueError(text)
    return int(text)


_CACHE_LIMIT = 4096
"""Entries each memo below keeps before it starts afresh: a control loop sends and
receives the same few lines over and over (N, O, H, D at a handful of speeds)."""


def _remember(memo: dict, key, value) -> None:
    if len(memo) >= _CACHE_LIMIT:
        memo.clear()
    memo[key] = value


class CommandError(ValueError):
    """A received command line that the robot would refuse."""


def _reply_pattern(command: CommandSpec) -> re.Pattern[bytes]:
    """The whole of a well-formed integer reply to `command`, its values in group 1."""
    fields = rb"(?:,-?[0-9]+)" + b"{%d}" % command.reply_fields
    return re.compile(re.escape(command.letter.lower().encode("ascii")) + b"(" + fields
                      + rb")[\r\n]*\Z")


def _uniform_range(command: CommandSpec) -> tuple[int, int] | None:
    ranges = set(command.reply_ranges)
    return ranges.pop() if len(ranges) == 1 else None


@dataclass(eq=False)
class CommandTable:
    """One robot's command set: what each letter takes and answers, both ways (compared by
    identity: a table is made once per robot)."""

    robot: str  # as messages name it: "unknown Khepera command 'Q'"
    commands: dict[str, CommandSpec]
    error_letter: str = "Z"  # the robot answers a refused command with this letter's reply
    _encoded: dict = field(default_factory=dict, repr=False)
    _parsed: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        # Per integer reply: a matcher and the one range all its values share (None if
        # they differ). A line that matches and fits is the reply; any other gets the full
        # check, which names what is wrong.
        self._shapes = {letter: (_reply_pattern(c).match, _uniform_range(c))
                        for letter, c in self.commands.items() if not c.reply_is_text}

    def __getitem__(self, letter: str) -> CommandSpec:
        return self.commands[letter]

    def __contains__(self, letter: object) -> bool:
        return letter in self.commands

    # -- client side: what the driver needs --------------------------------------------

    def encode_command(self, letter: str, *args: int, terminator: bytes = b"\n") -> bytes:
        """The bytes to send for one command, e.g. `encode_command("D", 5, -5)` -> b"D,5,-5\\n"."""
        key = (letter, args, terminator)
        data = self._encoded.get(key)
        # Only plain ints are remembered (True == 1 as a key, but a bool is refused).
        plain = not args or set(map(type, args)) == _INT_ONLY
        if data is not None and plain:
            return data
        data = self._encode_command(letter, args, terminator)
        if plain:
            _remember(self._encoded, key, data)
        return data

    def _encode_command(self, letter: str, args: tuple, terminator: bytes) -> bytes:
        command = self.commands.get(letter)
        if command is None:
            raise ValueError(f"unknown {self.robot} command {letter!r}; "
                             f"known: {''.join(self.commands)}")
        command.check_args(args)
        body = ",".join((letter, *(str(a) for a in args)))
        return body.encode("ascii") + terminator

    def parse_reply(self, letter: str, line: bytes) -> tuple:
        """The values of the reply to command `letter`, from one received line.

        Raises ProtocolError (carrying the raw line) when the line is not a well-formed
        reply to that command: the letter, the field count, plain decimals, and each value
        within what the robot can report (a caller must never take an unexpected line as
        data).
        """
        shape = self._shapes.get(letter)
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
        return self._parse_reply(letter, line)

    def _parse_reply(self, letter: str, line: bytes) -> tuple:
        command = self.commands[letter]
        text = line.rstrip(b"\r\n")
        try:
            decoded = text.decode("ascii")
        except UnicodeDecodeError:
            raise ProtocolError(f"reply to {letter} is not ASCII", line) from None
        fields = decoded.split(",")
        if fields[0] != letter.lower():
            raise ProtocolError(f"expected a reply starting with {letter.lower()!r}", line)
        values = fields[1:]
        if len(values) != command.reply_fields:
            raise ProtocolError(
                f"reply to {letter} should carry {command.reply_fields} value(s), "
                f"got {len(values)}", line)
        if command.reply_is_text:
            texts = tuple(v.strip() for v in values)
            if not all(texts):
                raise ProtocolError(f"reply to {letter} has an empty field", line)
            if not all(command.text_pattern.match(v) for v in texts):
                raise ProtocolError(f"reply to {letter} should carry version numbers", line)
            return texts
        try:
            numbers = tuple(_decimal(v) for v in values)
        except ValueError:
            raise ProtocolError(f"reply to {letter} should carry integers", line) from None
        for i, (v, (lo, hi)) in enumerate(zip(numbers, command.reply_ranges)):
            if not lo <= v <= hi:
                raise ProtocolError(
                    f"reply to {letter}: value {i + 1} is {v}, outside {lo}..{hi}", line)
        return numbers

    def is_reply(self, letter: str, line: bytes) -> bool:
        """Whether `line` is a well-formed reply to `letter` (the non-raising parse_reply)."""
        try:
            self.parse_reply(letter, line)
        except ProtocolError:
            return False
        return True

    @staticmethod
    def reply_letter_matches(letter: str, line: bytes) -> bool:
        """Whether `line` starts as a reply to `letter` does (used to spot stale lines)."""
        lower = letter.lower().encode("ascii")
        return line[:1] == lower and (len(line) == 1 or line[1:2] in (b",", b"\r", b"\n"))

    def is_error_reply(self, line: bytes) -> bool:
        """Whether `line` is the robot refusing a command (no reply of its own follows)."""
        return self.reply_letter_matches(self.error_letter, line)

    # -- server side: what the twin needs ----------------------------------------------

    def parse_command(self, line: bytes) -> tuple[str, tuple[int, ...]]:
        """Split one received command line (terminator removed) into letter and arguments."""
        parsed = self._parsed.get(line)
        if parsed is None:
            parsed = self._parse_command(line)
            _remember(self._parsed, line, parsed)
        return parsed

    def _parse_command(self, line: bytes) -> tuple[str, tuple[int, ...]]:
        try:
            text = line.decode("ascii")
        except UnicodeDecodeError:
            raise CommandError("command is not ASCII") from None
        fields = text.split(",")
        letter = fields[0]
        command = self.commands.get(letter)
        if command is None:
            raise CommandError(f"unknown command {letter!r}")
        try:
            args = tuple(_decimal(f) for f in fields[1:])
        except ValueError:
            raise CommandError(f"{letter}: arguments must be decimal integers") from None
        try:
            command.check_args(args, command.accepts)
        except ValueError as exc:
            raise CommandError(str(exc)) from None
        return letter, args

    @staticmethod
    def encode_reply(letter: str, values: tuple = ()) -> bytes:
        """The reply line the robot sends for `letter`, e.g. b"d\\r\\n" or b"h,12,-3\\r\\n"."""
        if not values:
            return letter.lower().encode("ascii") + REPLY_TERMINATOR
        return ((letter.lower() + "," + ",".join(map(str, values))).encode("ascii")
                + REPLY_TERMINATOR)


KHEPERA = CommandTable("Khepera", {
    s.letter: s
    for s in (
        spec("A", "set the speed PID gains", "kp,ki,kd", (UINT16,) * 3),
        spec("B", "read the BIOS and protocol versions", text_fields=2),
        spec("C", "move the wheels to absolute positions (pulses)", "left,right", (INT32,) * 2),
        spec("D", "set the wheel speeds (pulses per 10 ms)", "left,right", (SPEED,) * 2),
        spec("E", "read the wheel speeds (pulses per 10 ms)", reply=(SPEED,) * 2),
        spec("F", "set the position PID gains", "kp,ki,kd", (UINT16,) * 3),
        spec("G", "preset the position counters (pulses)", "left,right", (INT32,) * 2),
        spec("H", "read the position counters (pulses)", reply=(INT32,) * 2),
        spec("I", "read an A/D channel (0..1023)", "channel", ((0, 15),), reply=(TEN_BIT,)),
        spec("J", "set the position-mode speed and acceleration profile",
             "max_left,acc_left,max_right,acc_right", ((0, 127), (0, 255)) * 2),
        spec("K", "read the motion controller status", reply=(FLAG, FLAG, INT32) * 2),
        spec("L", "switch an LED (0 off, 1 on, 2 toggle)", "led,action", ((0, 1), (0, 2)),
             toggle=(1, 2)),
        spec("N", "read the eight proximity values (0..1023)", reply=(TEN_BIT,) * 8),
        spec("O", "read the eight ambient light values (0..1023)", reply=(TEN_BIT,) * 8),
    )
})
"""The Khepera I's command set (the Khepera II speaks the same)."""

COMMANDS: dict[str, CommandSpec] = KHEPERA.commands

encode_command = KHEPERA.encode_command
parse_reply = KHEPERA.parse_reply
is_reply = KHEPERA.is_reply
reply_letter_matches = CommandTable.reply_letter_matches
parse_command = KHEPERA.parse_command
encode_reply = CommandTable.encode_reply
