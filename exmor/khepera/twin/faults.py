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


@dataclass(frozen=True)
class Fault:
    kind: FaultKind
    seconds: float = 0.0  # LATE: extra delay
    size: int = 32  # NOISE: how many bytes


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

    def reset_next(self, after: int = 0) -> FaultPlan:
        return self._next(Fault(FaultKind.RESET), after)

    def disconnect_after(self, commands: int) -> FaultPlan:
        """The port vanishes once `commands` more commands have been answered."""
        return self.at(self.commands_seen + commands + 1, Fault(FaultKind.DISCONNECT))

    def take(self) -> list[Fault]:
        """Count one more command and return the faults that hit it."""
        self.commands_seen += 1
        faults = self._by_command.pop(self.commands_seen, [])
        self.injected.extend((self.commands_seen, f) for f in faults)
        return faults

    @property
    def pending(self) -> int:
        return sum(len(v) for v in self._by_command.values())
