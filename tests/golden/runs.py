"""Seeded golden runs: a handful of whole experiments whose results must not change by accident.

A refactor keeps them identical; a change that means to alter behaviour (the twin's physics,
a level's rules) records them again on purpose and says so in its commit:

    python -m tests.golden.runs --record

Wall-clock figures are left out; everything else a user sees in `--json` (outcome, times,
poses, contacts, stalls, escapes, recoveries, map scores) is compared.
"""

from __future__ import annotations

import io
import json
import os
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RECORDED = Path(__file__).with_name("recorded.json")

WALL_CLOCK_KEYS = {"wall_time"}

RUNS: dict[str, list[str]] = {
    "goal_vertex": ["run", "--world", "examples/worlds/several_obstacles.toml",
                    "--goal", "330,-420", "--goal-controller",
                    "examples/rules/goal_smooth.rules", "--seed", "3"],
    "goal_vertex_pushing": ["run", "--world", "examples/worlds/several_obstacles.toml",
                            "--goal", "330,-420", "--no-escape", "--seed", "3"],
    "explore_one_obstacle": ["run", "--world", "examples/worlds/one_obstacle.toml",
                             "--level", "explore", "--seed", "1"],
    "map_elfes_box": ["run", "--level", "map", "--map", "elfes", "--seed", "2",
                      "--max-time", "20"],
    "goal_open_arena": ["run", "--goal", "-300,350,90", "--seed", "4"],
    "compare_paper": ["compare", "examples/rules/fig7a_turn_then_go.rules",
                      "examples/rules/fig8a_move_while_turning.rules", "--seeds", "1"],
}


def _strip_wall_clock(value):
    if isinstance(value, dict):
        return {k: _strip_wall_clock(v) for k, v in value.items() if k not in WALL_CLOCK_KEYS}
    if isinstance(value, list):
        return [_strip_wall_clock(v) for v in value]
    return value


def run_one(name: str) -> object:
    """The named run's result: the JSON of `exmor run --json`, or compare's CSV rows."""
    from exmor.cli import main

    args = list(RUNS[name])
    tmp = tempfile.TemporaryDirectory()
    csv_file = Path(tmp.name) / "trials.csv"
    args += ["--json"] if args[0] == "run" else ["--csv", str(csv_file)]
    out, err = io.StringIO(), io.StringIO()
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        old = sys.stdout, sys.stderr
        sys.stdout, sys.stderr = out, err
        try:
            status = main(args)
        finally:
            sys.stdout, sys.stderr = old
    finally:
        os.chdir(cwd)
    if status != 0:
        raise RuntimeError(f"{name}: exit {status}: {err.getvalue()}")
    with tmp:
        if args[0] == "run":
            return _strip_wall_clock(json.loads(out.getvalue()))
        return csv_file.read_text().splitlines()


def record() -> None:
    results = {name: run_one(name) for name in RUNS}
    RECORDED.write_text(json.dumps(results, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    if sys.argv[1:] != ["--record"]:
        sys.exit("usage: python -m tests.golden.runs --record")
    record()
