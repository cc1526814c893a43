"""Run-loop figures: how fast experiments run on the twin, and `exmor compare` in parallel.

Run on demand: `python benchmarks/bench_session.py`. Prints figures; asserts nothing.

1. A goal run with avoidance and odometry (the paper's Figure 8a on the built-in box):
   simulated seconds per wall second at 9600 and 38400 baud, and the loop rate the
   student sees (ticks per simulated second, set by the cable).
2. `exmor compare` over 8 rule files x 4 goals, serial against parallel over the cores.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from pathlib import Path

from exmor.behaviours.percept import Goal
from exmor.commands.compare import DEFAULT_GOALS
from exmor.session.compare_trials import Trial, run_trials
from exmor.session.experiment import Experiment, build_session
from exmor.session.options import Options

ROOT = Path(__file__).resolve().parents[1]
RULES = ROOT / "examples" / "rules"


def goal_runs(baud: int, repeats: int = 5) -> tuple[float, float, float]:
    options = Options()
    options = options.replace(link=options.link.replace(baud=baud))
    sim = wall = ticks = 0.0
    for seed in range(repeats):
        session = build_session(Experiment(level="goal", goal=Goal(400, -300, -90), seed=seed,
                                           goal_file=RULES / "fig8a_move_while_turning.rules",
                                           options=options))
        t0 = time.perf_counter()
        result = session.run()
        wall += time.perf_counter() - t0
        session.close()
        sim += result.sim_time
        ticks += result.ticks
    return sim / wall, ticks / sim, wall / ticks * 1e6


def compare_timing(jobs: int) -> tuple[float, int]:
    with tempfile.TemporaryDirectory() as tmp:
        files = []
        sources = ["fig7a_turn_then_go.rules", "fig8a_move_while_turning.rules", "goal_smooth.rules"]
        for i in range(8):
            dest = Path(tmp) / f"student_{i}.rules"
            shutil.copy(RULES / sources[i % 3], dest)
            files.append(dest)
        trials = [Trial(f, Goal.parse(g), 0) for f in files for g in DEFAULT_GOALS]
        t0 = time.perf_counter()
        run_trials(trials, Experiment(level="goal", max_time=60), jobs)
        return time.perf_counter() - t0, len(trials)


def main() -> None:
    print("goal run with avoidance and odometry (Figure 8a, goal 400,-300,-90, 5 seeds)")
    print(f"{'baud':>6} {'sim/wall':>9} {'loop Hz (sim)':>14} {'CPU µs/tick':>12}")
    for baud in (9600, 38400):
        ratio, hz, us = goal_runs(baud)
        print(f"{baud:>6} {ratio:>8.0f}x {hz:>14.1f} {us:>12.0f}")
    print()
    cores = os.cpu_count() or 1
    serial, n = compare_timing(1)
    parallel, _ = compare_timing(cores)
    print(f"exmor compare, 8 files x 4 goals = {n} runs")
    print(f"  serial          {serial:6.2f} s")
    print(f"  {cores} processes     {parallel:6.2f} s   speed-up {serial / parallel:.2f}x")


if __name__ == "__main__":
    main()
