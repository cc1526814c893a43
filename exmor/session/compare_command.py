"""`exmor compare`: the paper's exercise as a tool.

Reach any goal in the shortest time with the fewest rules, then compare the students'
solutions: every rule file runs on every goal and seed on the twin, in parallel over the
cores, and the table ranks them by success, mean time to the goal and rule count.
"""

from __future__ import annotations

import argparse
import csv
import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from exmor.atomic import write_text_atomically
from exmor.behaviours.percept import Goal
from exmor.session.experiment import (Experiment, ExperimentError, build_session,
                                      controller_problem)
from exmor.session.options import OptionsError
from exmor.session.records import Outcome
from exmor.session.run_command import EXIT_BAD_INPUT, EXIT_DONE, read_options

DEFAULT_GOALS = ("300,0", "250,-300", "100,-400,0", "300,-200,-90")
"""Goals for the built-in 600 x 450 mm box, whose start (60, 60) faces +y by the left
wall: every goal lies ahead or to the right, clear of the walls."""


@dataclass(frozen=True)
class Trial:
    file: Path
    goal: Goal
    seed: int


@dataclass(frozen=True)
class TrialResult:
    file: str
    goal: str
    seed: int
    reached: bool
    time: float
    path_length: float
    collisions: int
    rules: int
    outcome: str
    error: str = ""


def _goal_text(goal: Goal) -> str:
    parts = [f"{goal.x:g}", f"{goal.y:g}"] + ([f"{goal.heading:g}"] if goal.heading is not None else [])
    return ",".join(parts)


def run_trial(trial: Trial, base: Experiment) -> TrialResult:
    """One rule file on one goal and seed (top level, so worker processes can run it)."""
    experiment = base.with_(goal_file=trial.file, goal=trial.goal, seed=trial.seed, level="goal")
    try:
        session = build_session(experiment)
    except ExperimentError as exc:
        return TrialResult(str(trial.file), _goal_text(trial.goal), trial.seed, False, 0.0,
                           0.0, 0, 0, "error", str(exc).splitlines()[0])
    try:
        result = session.run()
    finally:
        session.close()
    return TrialResult(
        str(trial.file), _goal_text(trial.goal), trial.seed,
        result.outcome is Outcome.GOAL_REACHED, result.sim_time, result.path_length or 0.0,
        result.collisions or 0, result.controllers.get("goal", {}).get("rules") or 0,
        result.outcome.value, result.message if result.outcome is Outcome.ERROR else "")


@dataclass
class Ranking:
    file: str
    rules: int
    trials: int
    reached: int
    mean_time: float | None  # over the trials that reached the goal
    mean_path: float | None
    collisions: int

    @property
    def success(self) -> float:
        return self.reached / self.trials if self.trials else 0.0


def rank(results: list[TrialResult]) -> list[Ranking]:
    """Best first: most goals reached, then least mean time, then fewest rules."""
    by_file: dict[str, list[TrialResult]] = {}
    for r in results:
        by_file.setdefault(r.file, []).append(r)
    table = []
    for file, rows in by_file.items():
        ok = [r for r in rows if r.reached]
        table.append(Ranking(
            file, max(r.rules for r in rows), len(rows), len(ok),
            sum(r.time for r in ok) / len(ok) if ok else None,
            sum(r.path_length for r in ok) / len(ok) if ok else None,
            sum(r.collisions for r in rows)))
    table.sort(key=lambda t: (-t.success, t.mean_time if t.mean_time is not None else float("inf"),
                              t.rules, t.file))
    return table


def format_table(table: list[Ranking]) -> str:
    header = f"{'#':>2}  {'file':<34} {'reached':>8} {'mean time':>10} {'rules':>5} {'path':>8} {'collisions':>10}"
    lines = [header, "-" * len(header)]
    for i, t in enumerate(table, 1):
        time = f"{t.mean_time:.2f} s" if t.mean_time is not None else "-"
        path = f"{t.mean_path:.0f} mm" if t.mean_path is not None else "-"
        name = Path(t.file).name
        lines.append(f"{i:>2}  {name:<34} {t.reached:>3}/{t.trials:<4} {time:>10} "
                     f"{t.rules:>5} {path:>8} {t.collisions:>10}")
    return "\n".join(lines)


def run_trials(trials: list[Trial], base: Experiment, jobs: int,
               progress: TextIO | None = None) -> list[TrialResult]:
    """All trials, over `jobs` processes (1: in this process), reporting progress."""
    results: list[TrialResult] = []

    def tick() -> None:
        if progress is not None:
            done = len(results)
            width = 30
            filled = width * done // len(trials)
            progress.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{len(trials)}")
            progress.flush()

    tick()
    if jobs <= 1:
        for trial in trials:
            results.append(run_trial(trial, base))
            tick()
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            for future in as_completed([pool.submit(run_trial, t, base) for t in trials]):
                results.append(future.result())
                tick()
    if progress is not None:
        progress.write("\n")
    order = {(str(t.file), _goal_text(t.goal), t.seed): i for i, t in enumerate(trials)}
    results.sort(key=lambda r: order[(r.file, r.goal, r.seed)])
    return results


def write_csv(path: Path, results: list[TrialResult]) -> None:
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(["file", "goal", "seed", "reached", "time", "path_length", "collisions",
                     "rules", "outcome", "error"])
    for r in results:
        writer.writerow([r.file, r.goal, r.seed, int(r.reached), f"{r.time:.3f}",
                         f"{r.path_length:.1f}", r.collisions, r.rules, r.outcome, r.error])
    write_text_atomically(path, buffer.getvalue())


def add_compare_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "compare", help="run goal rule files on several goals and seeds and rank them",
        description="The paper's exercise: every rule file drives the goal level on every "
                    "goal and seed, on the twin; the table ranks the files by goals "
                    "reached, mean time to the goal and rule count.")
    p.add_argument("files", nargs="+", type=Path, metavar="FILE", help="goal rule files")
    p.add_argument("--world", type=Path, help="world TOML file (default: the built-in empty box)")
    p.add_argument("--goals", nargs="+", metavar="X,Y[,H]", default=list(DEFAULT_GOALS),
                   help=f"goals relative to the start (default: {' '.join(DEFAULT_GOALS)})")
    p.add_argument("--seeds", type=int, default=3, help="seeds 0..N-1 per goal (default 3)")
    p.add_argument("--ideal", action="store_true", help="switch the twin's noise off")
    p.add_argument("--max-time", type=float, default=60.0, help="simulated seconds per trial")
    p.add_argument("--avoid", type=Path, help="rule file for the avoid level")
    p.add_argument("--options", type=Path, help="options file")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                   help="processes in parallel (default: the number of cores)")
    p.add_argument("--csv", type=Path, help="write every trial to this CSV file")
    p.set_defaults(func=compare_command)


def compare_command(args: argparse.Namespace, out: TextIO | None = None,
                    err: TextIO | None = None) -> int:
    out = out or sys.stdout
    err = err or sys.stderr
    try:
        goals = [Goal.parse(g) for g in args.goals]
    except ValueError as exc:
        print(f"exmor compare: --goals: {exc}", file=err)
        return EXIT_BAD_INPUT
    if args.seeds < 1 or args.max_time <= 0 or args.jobs < 1:
        print("exmor compare: --seeds, --max-time and --jobs must be positive", file=err)
        return EXIT_BAD_INPUT
    try:
        options, options_path = read_options(args.options)
    except OptionsError as exc:
        print(f"exmor compare: {exc}", file=err)
        return EXIT_BAD_INPUT
    base = Experiment(level="goal", world=args.world, ideal=args.ideal, avoid_file=args.avoid,
                      max_time=args.max_time, options=options, options_path=options_path)
    # Check the world, the avoid file and every goal file before spending minutes on runs.
    try:
        build_session(base.with_(goal=goals[0])).close()
    except ExperimentError as exc:
        print(f"exmor compare: {exc}", file=err)
        return EXIT_BAD_INPUT
    bad = 0
    for file in args.files:
        problem = controller_problem(base, "goal", file)
        if problem is not None:
            print(f"exmor compare: {problem}", file=err)
            bad += 1
    if bad:
        return EXIT_BAD_INPUT
    trials = [Trial(f, g, s) for f in args.files for g in goals for s in range(args.seeds)]
    results = run_trials(trials, base, args.jobs, progress=err)
    print(format_table(rank(results)), file=out)
    if args.csv:
        write_csv(args.csv, results)
    return EXIT_DONE
