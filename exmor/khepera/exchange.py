"""One command, one reply: the exchange under the driver, whatever the robot.

It keeps strictly one command in flight, drains stale input before each command, and takes
a line as the reply only when it is one: the command's letter, its field count, values the
robot can report, no second such line in the same exchange, and (for the position counters)
a change the wheels could have made. Every other line is counted as stray and skipped while
the true reply is awaited; a reply that is missing, refused or ambiguous is asked for again
a bounded number of times (docs/link.md, "Stray lines"). The robot profile gives the
command table, the reset banner and how the counters wrap.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import serial

from exmor.khepera.counter_check import CounterCheck
from exmor.khepera.errors import ConnectionLost, LinkTimeout, ProtocolError
from exmor.khepera.profiles import KHEPERA_1, RobotProfile

log = logging.getLogger("exmor.khepera.driver")


class PortLike(Protocol):
    """What the driver needs of a port; `serial.Serial` and the twin's port both fit."""

    timeout: float | None

    def write(self, data: bytes) -> int | None: ...

    def read_until(self, expected: bytes = b"\n", size: int | None = None) -> bytes: ...

    def reset_input_buffer(self) -> None: ...

    def close(self) -> None: ...


Trace = Callable[[bytes, bytes | None], None]
"""Called after each exchange with the command sent and the reply line (None: none came)."""

_PORT_ERRORS = (serial.SerialException, OSError)

MAX_LINES_PER_ATTEMPT = 16
"""Lines read while one reply is awaited before the attempt is given up, so a port that
streams lines (a rogue device, a loop-back cable) cannot hold a command for ever."""


@dataclass(slots=True)
class _Attempt:
    """What one send of a command brought back."""

    values: tuple | None = None  # the reply taken, or None
    line: bytes | None = None  # the reply line taken, else the last line seen
    failure: ProtocolError | None = None  # why no reply was taken, when lines came
    answered: bool = False  # a line of the command's own letter came (its reply, maybe garbled)


def _reply_clock(port: Any) -> Callable[[], float]:
    """The clock replies arrive on: a port that keeps its own time (the twin on simulated
    time) offers it as `port.clock`; a cable runs on the wall clock."""
    now = getattr(getattr(port, "clock", None), "now", None)
    return now if callable(now) else time.monotonic


class Exchange:
    """Commands and replies with one robot through `port` (the driver's machinery)."""

    def __init__(
        self,
        port: PortLike,
        *,
        timeout: float = 0.5,
        retries: int = 2,
        terminator: bytes = b"\n",
        trace: Trace | None = None,
        profile: RobotProfile = KHEPERA_1,
    ) -> None:
        if timeout <= 0:
            raise ValueError(f"timeout must be positive, got {timeout}")
        if retries < 0:
            raise ValueError(f"retries must be 0 or more, got {retries}")
        if terminator not in (b"\n", b"\r", b"\r\n"):
            raise ValueError(f"terminator must be LF, CR or CRLF, got {terminator!r}")
        self.port = port
        self.profile = profile
        self.table = profile.commands
        self.verbs = profile.verbs
        self.timeout = timeout
        self.retries = retries
        self.terminator = terminator
        self.trace = trace
        self.exchanges = 0
        self.retried = 0
        self.resets = 0  # reset banners seen: the robot restarted (counters cleared, stopped)
        self.stray = 0  # lines (or pieces of lines) received and not taken as a reply
        self.doubtful = 0  # replies taken that a later, second reply to the same command put in doubt
        self.counters = CounterCheck(_reply_clock(port), profile.units)
        self._wrapped: tuple[tuple[int, ...], tuple[int, ...]] | None = None  # (raw, unwrapped)
        self._last_letter: str | None = None  # the last command answered
        self._late_due = 0  # its replies still on their way (attempts that timed out)
        self._lost = False
        self._closed = False
        port.timeout = timeout

    # -- the exchange ---------------------------------------------------------------

    def command(self, letter: str, *args: int) -> tuple[Any, ...]:
        """Send one command and return the values of its reply.

        Raises LinkTimeout when no reply came after the retries, ProtocolError (with the
        raw line) when the lines that came were never the reply, ConnectionLost when the
        port failed.
        """
        if self._closed:
            raise ConnectionLost("the link is closed")
        if self._lost:
            raise ConnectionLost("the connection to the robot was lost earlier")
        table = self.table
        data = table.encode_command(letter, *args, terminator=self.terminator)
        # Toggling an LED is the one command that is not idempotent: never resend it.
        attempts_allowed = 1 if table.commands[letter].toggles(args) else 1 + self.retries
        reads_counters = letter == self.verbs.read_counters
        failure: ProtocolError | None = None
        refused_jump: tuple[tuple[int, int], float] | None = None
        late_due = 0  # earlier attempts of this command whose reply may still come
        for attempt in range(attempts_allowed):
            if attempt:
                self.retried += 1
            self._drain()
            try:
                self.port.write(data)
            except _PORT_ERRORS as exc:
                raise self._lose(exc) from exc
            self.exchanges += 1
            got = self._await_reply(letter, data, late_due)
            if not got.answered:
                late_due += 1
            raw = got.values if reads_counters else None
            if raw is not None:
                got.values = self._unwrap(raw)
            if raw is not None and not self.counters.plausible(got.values, refused_jump):
                self.stray += 1
                got.failure = ProtocolError(
                    f"the position counters jumped from {self.counters.reference} to "
                    f"{got.values}, further than the wheels could turn; asked again", got.line)
                refused_jump = (got.values, self.counters.now())
                got.values = None
            if got.values is not None:
                self._last_letter, self._late_due = letter, late_due
                self._acknowledged(letter, args)
                if raw is not None and self.profile.counter_modulus is not None:
                    self._wrapped = (raw, got.values)  # the reading taken: the next's reference
                return got.values
            failure = got.failure
            log.debug("no reply taken for %r (attempt %d): %s", data, attempt + 1, failure)
        if failure is not None:
            raise failure
        raise LinkTimeout(data, self.timeout, attempts_allowed)

    def _acknowledged(self, letter: str, args: tuple[int, ...]) -> None:
        """Tell the counter check what the robot has just accepted."""
        verbs = self.verbs
        if letter == verbs.set_speed:
            self.counters.speeds_set(args)
        elif letter == verbs.move_to:
            self.counters.moving_to_position()
        elif letter == verbs.set_counters:
            self.counters.preset(args)
            self._wrapped = (args, args)

    def _unwrap(self, raw: tuple[int, ...]) -> tuple[int, ...]:
        """Counters that wrap (the e-puck1's 16 bits) as counts that run on from the last
        reading taken (`command` keeps it, once this one is taken too)."""
        modulus = self.profile.counter_modulus
        if modulus is None or self._wrapped is None:
            return raw
        (last_raw, last), half = self._wrapped, modulus // 2
        return tuple(c + (r - lr + half) % modulus - half
                     for r, lr, c in zip(raw, last_raw, last))

    def _await_reply(self, letter: str, data: bytes, late_due: int) -> _Attempt:
        """Read until the reply to `letter`: lines that are not it are counted and skipped,
        except a reset banner or an error reply, which end the attempt (no reply follows)."""
        got = _Attempt()
        table = self.table
        for _ in range(MAX_LINES_PER_ATTEMPT):
            line = self._read_line()
            if line is None:
                break
            got.line = line
            try:
                values = table.parse_reply(letter, line)
            except ProtocolError as exc:
                got.failure = exc
                got.answered |= table.reply_letter_matches(letter, line)
                if self._count_stray(line) or table.is_error_reply(line):
                    got.answered = True
                    break
                continue
            got.answered = True
            got.values, got.failure = values, None
            extra = table.commands[letter].extra_lines
            if extra:
                got.values = values + self._extra_lines(extra)
            self._refuse_if_ambiguous(letter, got, late_due)
            break
        else:
            got.failure = ProtocolError(f"{MAX_LINES_PER_ATTEMPT} lines came and none was the "
                                        f"reply to {letter}", got.line or b"")
        if self.trace is not None:
            self.trace(data, got.line)
        return got

    def _extra_lines(self, count: int) -> tuple[str, ...]:
        """The lines that belong to a reply (the e-puck's V answers two), as text; a line
        that does not come in time is simply missing."""
        lines = []
        for _ in range(count):
            line = self._read_line()
            if line is None:
                break
            lines.append(line.decode("ascii", "replace").strip())
        return tuple(lines)

    def _refuse_if_ambiguous(self, letter: str, got: _Attempt, late_due: int) -> None:
        """Read what already follows the reply: a second well-formed reply to the same
        command means one of them is a stray, and which cannot be told, so none is taken
        (unless earlier attempts timed out: then their late replies are genuine, and the
        newest is taken). A reply without values is taken either way."""
        if self._waiting() <= 0:  # the usual case: nothing follows the reply
            return
        rivals: list[tuple[bytes, tuple]] = []
        for _ in range(MAX_LINES_PER_ATTEMPT):
            if self._waiting() <= 0:
                break
            line = self._read_line()
            if line is None:
                break
            try:
                rivals.append((line, self.table.parse_reply(letter, line)))
            except ProtocolError:
                self._count_stray(line)
        if not rivals or not got.values:
            self.stray += len(rivals)
            return
        if len(rivals) <= late_due:  # all genuine: the newest is taken
            self.stray += len(rivals)
            got.line, got.values = rivals[-1]
            return
        self.stray += 1 + len(rivals)  # none is taken
        got.failure = ProtocolError(
            f"{1 + len(rivals)} replies to {letter} came for one command: a stray line among "
            f"them cannot be told from the reply", rivals[-1][0])
        got.line, got.values = rivals[-1][0], None

    def _drain(self) -> None:
        """Throw away what arrived unasked (a late reply, the rest of a banner) before a
        command, counting each line or piece of a line."""
        waiting = self._waiting()
        if waiting > 0:
            *lines, partial = self._io(self.port.read, waiting).split(b"\n")
            for line in lines:
                if line.strip(b"\r\0"):
                    self._count_stray(line)
            if partial.strip(b"\r\0"):  # the rest comes later, and will not be a reply
                self.stray += 1
                self._note_banner(partial)
        try:
            self.port.reset_input_buffer()
        except _PORT_ERRORS as exc:
            raise self._lose(exc) from exc

    def _count_stray(self, line: bytes) -> bool:
        """Count a line (or piece) not taken as a reply; True when it is the reset banner.

        A well-formed reply to the previous command puts the reply taken for it in doubt
        (that one may have been a stray that came first), unless it is the late reply of an
        attempt that timed out."""
        self.stray += 1
        if self._last_letter is not None and self.table.is_reply(self._last_letter, line):
            if self._late_due:
                self._late_due -= 1
            else:
                self.doubtful += 1
                log.warning("a second reply to %s came after the one taken: %r",
                            self._last_letter, line)
        return self._note_banner(line)

    def _waiting(self) -> int:
        try:
            waiting = getattr(self.port, "in_waiting", 0)
        except _PORT_ERRORS as exc:
            raise self._lose(exc) from exc
        return waiting if isinstance(waiting, int) else 0

    def _note_banner(self, data: bytes) -> bool:
        if self.profile.banner_marker not in data.upper():
            return False
        self.resets += 1  # the robot restarted; the caller decides what that means
        self.counters.stopped()
        self._wrapped = None
        log.warning("the robot sent its reset banner: %r", data)
        return True

    def _read_line(self) -> bytes | None:
        """The next non-empty line, or None when the timeout passed first (a piece of a
        line cut by the timeout is counted as stray)."""
        for _ in range(MAX_LINES_PER_ATTEMPT):
            try:
                line = self.port.read_until(b"\n")
            except _PORT_ERRORS as exc:
                raise self._lose(exc) from exc
            if not line or not line.endswith(b"\n"):
                if line.strip(b"\r\0"):
                    self.stray += 1
                return None
            if line.strip(b"\r\n\0"):
                return line
        return None

    def _io(self, fn: Callable[..., Any], *args: Any) -> Any:
        try:
            return fn(*args)
        except _PORT_ERRORS as exc:
            raise self._lose(exc) from exc

    def _lose(self, exc: Exception) -> ConnectionLost:
        """The port failed: the link is lost for good (the hot calls above catch this
        themselves rather than through `_io`, one call fewer each)."""
        self._lost = True
        return ConnectionLost(f"connection to the robot lost: {exc}")
