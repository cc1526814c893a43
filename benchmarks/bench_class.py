"""A class graded at once: `exmor compare` on 30 rule files x 10 goals x 5 seeds.

Run on demand: `python benchmarks/bench_class.py [--jobs 2] [--repeats 1] [--robot MODEL]`
(the class's robot: khepera1 by default, khepera2 or epuck). Prints figures;
asserts nothing. The 30 files are the three shipped goal rule files, ten copies of each that
differ by a comment line (a class's texts differ, so each is compiled on its own), in the
goal exercise's default open arena with its six default goals and four more. The command
runs as a teacher runs it, in a fresh process (`python -m exmor compare`), so process start,
imports, world loading and the workers' start-up are counted (the modules' compiled
bytecode cached, as a teacher's Python keeps it). Issue 17's target: 1,500
trials on 2 processes in at most 25 s of wall time.
"""

from __future__ import annotations

import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from exmor.khepera.profiles import PROFILES

ROOT = Path(__file__).resolve().parents[1]
RULES = ROOT / "examples" / "rules"
SOURCES = ("fig7a_turn_then_go.rules", "fig8a_move_while_turning.rules", "goal_smooth.rules")
GOALS = ("0,-450", "200,-450", "350,350", "-300,350", "-250,-400", "-450,0",
         "300,0", "-200,-200", "150,300", "400,-150")
SEEDS = 5


def class_folder(folder: Path, students: int = 30) -> None:
    """`students` rule files, each a shipped goal file with its own first line."""
    for i in range(students):
        source = RULES / SOURCES[i % len(SOURCES)]
        text = f"// student {i + 1:02d}\n" + source.read_text(encoding="utf-8")
        (folder / f"student_{i + 1:02d}.rules").write_text(text, encoding="utf-8")


def teachers_environment() -> dict[str, str]:
    """This environment as a teacher's Python has it: compiled modules cached between runs.
    Where PYTHONDONTWRITEBYTECODE is set (as on our CI machines), every fresh process
    compiled all of ExmoR again; the cache then goes under the temporary folder, as the
    test suite's does, not into the checkout."""
    env = dict(os.environ)
    if env.pop("PYTHONDONTWRITEBYTECODE", None) is not None:
        env.setdefault("PYTHONPYCACHEPREFIX",
                       os.path.join(tempfile.gettempdir(), "exmor-bench-pycache"))
    return env


def grade(folder: Path, jobs: int, csv_path: Path, robot: str = "khepera1"
          ) -> tuple[float, int, float, int]:
    """(wall s, trials, simulated s, exit status) of one `exmor compare` over `folder`."""
    command = [sys.executable, "-m", "exmor", "compare", str(folder), "--goals", *GOALS,
               "--seeds", str(SEEDS), "--jobs", str(jobs), "--csv", str(csv_path),
               "--robot", robot]
    t0 = time.perf_counter()
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True,
                          env=teachers_environment())
    wall = time.perf_counter() - t0
    with csv_path.open(encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    return wall, len(rows), sum(float(r["time"]) for r in rows), done.returncode


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--robot", default="khepera1", choices=tuple(PROFILES))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "class"
        folder.mkdir()
        class_folder(folder)
        # Once before the timed runs, as a teacher has run the program before: the modules
        # are then compiled (see teachers_environment).
        subprocess.run([sys.executable, "-m", "exmor", "compare", "--help"], cwd=ROOT,
                       capture_output=True, env=teachers_environment(), check=True)
        walls = []
        for k in range(args.repeats):
            wall, trials, sim, status = grade(folder, args.jobs, Path(tmp) / f"trials{k}.csv",
                                              args.robot)
            walls.append(wall)
            print(f"run {k + 1}: {trials} trials, {sim:.0f} simulated s, {wall:.1f} s wall on "
                  f"{args.jobs} processes ({sim / wall / args.jobs:.0f}x real time per process),"
                  f" exit {status}")
        print(f"best {min(walls):.1f} s, median {statistics.median(walls):.1f} s "
              f"(target: at most 25 s for 1,500 trials on 2 processes)")


if __name__ == "__main__":
    main()
