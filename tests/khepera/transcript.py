"""Reading literal transcripts: `> COMMAND` lines sent, `< REPLY` lines answered, `~ S` waits."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).parent / "transcripts"


@dataclass
class Step:
    command: str
    replies: list[str] = field(default_factory=list)
    wait_before: float = 0.0


def load(name: str) -> list[Step]:
    steps: list[Step] = []
    wait = 0.0
    for raw in (HERE / name).read_text().splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("> "):
            steps.append(Step(line[2:], wait_before=wait))
            wait = 0.0
        elif line.startswith("< "):
            steps[-1].replies.append(line[2:])
        elif line.startswith("~ "):
            wait += float(line[2:])
        else:
            raise ValueError(f"{name}: cannot read transcript line {raw!r}")
    return steps


def fields(reply: str) -> tuple:
    """The values of a reply line, read the naive way (independent of the codec)."""
    parts = reply.split(",")[1:]
    return tuple(int(p) if p.lstrip("-").isdigit() else p for p in parts)
