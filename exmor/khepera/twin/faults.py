"""Faults the twin can inject into its link, for tests and for reliability work.

A plan holds faults keyed by the number of the command they hit (1 for the first command
the device receives, counting every command line); `*_next` helpers schedule relative to
the commands seen so far. Each fault hits one reply.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class FaultKind(Enum):
    DROP = "drop"  # the command is executed, its reply never sent
    GARBLE = "garble"  # some bytes of the reply are flipped
    LATE = "late"  # the reply comes `seconds` later than it should
    NOISE = "noise"  # a burst of random bytes before the reply, as a wrong baud rate gives
    RESET = "reset"  # the robot resets: the banner instead of the reply, motors stop, counters clear
    DISCONNECT = "disconnect"  # the port vanishes: every later read or write fails
    STRAY = "stray"  # an extra line besides the reply: before it, after it, or instead of it


STRAY_PLACES = ("before", "after", "instead")
"""Where a stray line goes: ahead of the reply (as one burst), behind it (sent as soon as
the reply is out, so it arrives while the host may already be sending its next command),
or in place of it (the reply is lost)."""


@dataclass(frozen=True)
class Fault:
    kind: FaultKind
    seconds: float = 0.0  # LATE: extra delay
    size: int = 32  # NOISE: how many bytes
    line: bytes = b""  # STRAY: the line, without its CR LF
    where: str = "before"  # STRAY: one of STRAY_PLACES
    letter: str = ""  # hits only a command of this letter: it waits for the next one


class FaultPlan:
    """Faults scheduled by command number."""

    def __init__(self) -> None:
        self._by_command: dict[int, list[Fault]] = {}
        self.commands_seen = 0
        self.injected: list[tuple[int, Fault]] = []

    def at(self, command_number: int, fault: Fault) -> FaultPlan:
        if command_number < 1:
            raise ValueError(f"command numbers start at 1, got {command_number}")
        self._by_command.setdefault(command_number, []).append(fault)
        return self

    def _next(self, fault: Fault, after: int) -> FaultPlan:
        return self.at(self.commands_seen + 1 + after, fault)

    def drop_next(self, after: int = 0) -> FaultPlan:
        """Drop the reply of the next command (or of the one `after` commands later)."""
        return self._next(Fault(FaultKind.DROP), after)

    def garble_next(self, after: int = 0) -> FaultPlan:
        return self._next(Fault(FaultKind.GARBLE), after)

    def late_next(self, seconds: float, after: int = 0) -> FaultPlan:
        if seconds <= 0:
            raise ValueError("a late reply needs a positive delay")
        return self._next(Fault(FaultKind.LATE, seconds=seconds), after)

    def noise_next(self, size: int = 32, after: int = 0) -> FaultPlan:
        return self._next(Fault(FaultKind.NOISE, size=size), after)

    def stray_next(self, line: bytes, where: str = "before", after: int = 0,
                   letter: str = "") -> FaultPlan:
        """Send `line` (e.g. b"h,0,0") besides the next reply, `where` in STRAY_PLACES;
        with `letter`, besides the reply to the next command of that letter."""
        if where not in STRAY_PLACES:
            raise ValueError(f"where must be one of {', '.join(STRAY_PLACES)}, got {where!r}")
        if not line or b"\n" in line or b"\r" in line:
            raise ValueError(f"a stray line is one line without its terminator, got {line!r}")
        return self._next(Fault(FaultKind.STRAY, line=line, where=where, letter=letter), after)

    def reset_next(self, after: int = 0) -> FaultPlan:
        return self._next(Fault(FaultKind.RESET), after)

    def disconnect_after(self, commands: int) -> FaultPlan:
        """The port vanishes once `commands` more commands have been answered."""
        return self.at(self.commands_seen + commands + 1, Fault(FaultKind.DISCONNECT))

    def take_line(self, line: bytes) -> list[Fault]:
        """`take` for a received command line: its letter is decoded only when a fault
        is waiting (every command passes here)."""
        if not self._by_command:
            self.commands_seen += 1
            return []
        return self.take(line[:1].decode("ascii", "replace"))

    def take(self, letter: str = "") -> list[Fault]:
        """Count one more command (of `letter`) and return the faults that hit it; a fault
        for another letter moves on to the next command."""
        self.commands_seen += 1
        if not self._by_command:
            return []
        faults: list[Fault] = []
        for fault in self._by_command.pop(self.commands_seen, []):
            if fault.letter and fault.letter != letter:
                self._by_command.setdefault(self.commands_seen + 1, []).append(fault)
            else:
                faults.append(fault)
        self.injected.extend((self.commands_seen, f) for f in faults)
        return faults

    @property
    def pending(self) -> int:
        return sum(len(v) for v in self._by_command.values())
