"""Run-loop figures: how fast experiments run on the twin, and `exmor compare` in parallel.

Run on demand: `python benchmarks/bench_session.py`. Prints figures; asserts nothing.

1. A goal run with avoidance and odometry (the paper's Figure 8a on the built-in open
   arena): simulated seconds per wall second at 9600 and 38400 baud, and the loop rate the
   student sees (ticks per simulated second, set by the cable); at 9600 baud also with an
   Elfes map of 5 mm cells built on the way. Best and median of `--repeats` measurements
   (issue 17's targets: 800x without a map, 500x with one).
2. `exmor compare` over 8 rule files x 4 goals, serial against parallel over the cores.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from exmor.behaviours.percept import Goal
from exmor.commands.compare import DEFAULT_GOALS
from exmor.session.compare_trials import Trial, run_trials
from exmor.session.experiment import Experiment, build_session
from exmor.session.mapping import MapSettings
from exmor.session.options import Options

ROOT = Path(__file__).resolve().parents[1]
RULES = ROOT / "examples" / "rules"


def goal_runs(baud: int, seeds: int = 5, mapping: bool = False) -> tuple[float, float, float]:
    """(sim/wall ratio, ticks per simulated s, wall µs per tick) over `seeds` goal runs."""
    options = Options()
    options = options.replace(link=options.link.replace(baud=baud))
    sim = wall = ticks = 0.0
    for seed in range(seeds):
        session = build_session(Experiment(level="goal", goal=Goal(400, -300, -90), seed=seed,
                                           goal_file=RULES / "fig8a_move_while_turning.rules",
                                           options=options,
                                           map=MapSettings(method="elfes") if mapping else None))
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
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="measurements per figure")
    args = parser.parse_args()
    print("goal run with avoidance and odometry (Figure 8a, goal 400,-300,-90, 5 seeds), "
          f"best and median of {args.repeats}")
    print(f"{'baud':>6} {'map':>6} {'sim/wall best':>14} {'median':>7} {'loop Hz (sim)':>14} "
          f"{'wall µs/tick best':>17} {'median':>7}")
    for baud, mapping in ((9600, False), (9600, True), (38400, False)):
        runs = [goal_runs(baud, mapping=mapping) for _ in range(args.repeats)]
        ratios, us = [r[0] for r in runs], [r[2] for r in runs]
        print(f"{baud:>6} {'elfes' if mapping else '-':>6} {max(ratios):>13.0f}x "
              f"{statistics.median(ratios):>6.0f}x {runs[0][1]:>14.1f} {min(us):>17.0f} "
              f"{statistics.median(us):>7.0f}")
    print()
    cores = os.cpu_count() or 1
    serial, n = compare_timing(1)
    parallel, _ = compare_timing(cores)
    print(f"exmor compare, 8 files x 4 goals = {n} runs")
    print(f"  serial          {serial:6.2f} s")
    print(f"  {cores} processes     {parallel:6.2f} s   speed-up {serial / parallel:.2f}x")


if __name__ == "__main__":
    main()
