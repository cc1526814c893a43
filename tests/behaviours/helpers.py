"""Hand-made percepts and tiny controllers for the behaviour tests."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from exmor.behaviours import ControlOutput, Goal, MotionCommand, Percept, Pose, STOP

ROOT = Path(__file__).resolve().parents[2]
RULES = ROOT / "examples" / "rules"

NOTHING_SEEN = (math.inf,) * 8


def percept(*, distances: Mapping[int, float] | None = None, pose: Pose = Pose(),
            goal: Goal | None = None, command: MotionCommand = STOP,
            time: float = 0.0) -> Percept:
    """A percept with nothing seen except the sensors given as {index: mm}."""
    seen = list(NOTHING_SEEN)
    raw = [0] * 8
    for index, mm in (distances or {}).items():
        seen[index] = mm
        raw[index] = 500
    return Percept(time=time, raw=tuple(raw), ambient=(450,) * 8, distances=tuple(seen),
                   pose=pose, command=command, goal=goal)


@dataclass
class Scripted:
    """A controller that answers what it is told, and remembers what it was asked."""

    answer: ControlOutput | None
    name: str = "scripted"
    reads: frozenset[str] = frozenset()
    asked: list[dict[str, float]] = field(default_factory=list)

    def decide(self, inputs: Mapping[str, float]) -> ControlOutput | None:
        self.asked.append(dict(inputs))
        return self.answer


def says(v: float, phi: float, fired: str = "0", visited: tuple[str, ...] = ("0",)) -> Scripted:
    return Scripted(ControlOutput(MotionCommand(v, phi), fired, visited))


def silent() -> Scripted:
    return Scripted(None)


@dataclass
class RecordingSink:
    """A map sink that keeps the percepts it was given."""

    seen: list[Percept] = field(default_factory=list)

    def update(self, percept: Percept) -> None:
        self.seen.append(percept)
