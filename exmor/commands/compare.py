"""`exmor compare`: a class's solutions to one exercise, run and ranked.

The paper's exercise is the default (`--level goal`): reach any goal in the shortest time
with the fewest rules; every goal rule file runs on every goal and seed on the twin. Two
more exercises use the lower levels: `--level avoid` (an avoid controller keeps the
forward-driving robot off every obstacle: trials without a contact, then the longest path)
and `--level follow-wall` (a wall follower goes once round: loops closed, then the shortest
time). Trials run in parallel over the cores; the table ranks by success, then the
exercise's measure, then rule count.

This module reads the arguments and puts the pieces together: the files
(controller_arguments, compare_names, compare_checks), the trials (compare_trials), the
ranking (compare_ranking) and what is written (compare_csv, compare_report).
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
import tempfile
from contextlib import ExitStack
from pathlib import Path
from typing import TextIO

from exmor.commands import SUMMARIES
from exmor.behaviours.percept import Goal
from exmor.coordinate_options import finite_number, number_list, whole_number
from exmor.file_options import file_name, output_file
from exmor.session.compare_checks import check_file, mark_same_programs
from exmor.file_kinds import COMPARE_REPORT, FILES_SUMMARY, TRIALS_TABLE
from exmor.output_places import OutputPlace, OutputPlaceError, check_places, derived
from exmor.session.compare_csv import summary_path, write_csvs
from exmor.session.compare_exercise import EXERCISES, Exercise
from exmor.session.controller_arguments import InputError, expand_arguments
from exmor.session.compare_names import distinct_names
from exmor.session.compare_ranking import format_table, standings
from exmor.session.compare_report import ReportSettings, write_report
from exmor.session.compare_trials import Interrupted, Trial, TrialResult, run_trials
from exmor.session.experiment import (Experiment, ExperimentError, build_session,
                                      goal_at_start, goal_text, twin_goal_problem)
from exmor.session import stalls
from exmor.khepera.profiles import DEFAULT_ROBOT
from exmor.session.options import OptionsError
from exmor.session.robot_choice import add_robot_option, choose_robot
from exmor.commands.run import (EXIT_BAD_INPUT, EXIT_DONE, EXIT_FAILED, EXIT_INTERRUPTED,
                                read_options)


DEFAULT_GOALS = ("0,-450", "200,-450", "350,350", "-300,350", "-250,-400", "-450,0")
"""Goals for the built-in open arena (link.OPEN_ARENA_TOML), 400-500 mm from the start in
every direction: to the side, ahead, and behind, where turning costs most. Each is reached
on a straight line with the robot's body more than 100 mm from every wall. None has a
heading: Figures 7a and 8a do not steer the heading at the goal."""


def log_path(folder: Path, name: str, goal: Goal | None, seed: int) -> Path:
    """Where one trial's run log goes under `folder`: a folder per file (its table name,
    `/` made `__`), a log per goal and seed."""
    trial = f"goal_{goal_text(goal).replace(',', '_')}" if goal is not None else "trial"
    return folder / name.replace("/", "__") / f"{trial}-seed{seed}.csv"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "compare", help=SUMMARIES["compare"],
        description="The paper's exercise (--level goal): every rule file drives the goal "
                    "level on every goal and seed, on the twin; the table ranks the files "
                    "by goals reached, mean time to the goal and rule count. --level avoid "
                    "ranks avoid controllers by trials without a contact, then the longest "
                    "path; --level follow-wall ranks wall followers by loops closed, then "
                    "the shortest time. A file that does not compile is listed with its "
                    "first errors and the others are ranked (exit status 1).")
    p.add_argument("files", nargs="+", type=file_name, metavar="FILE",
                   help="controller files (rules or .fcl) of the exercise's level, "
                        "folders (every .rules and .fcl file under one, hidden ones "
                        "skipped) or patterns such as 'hand-ins/*/goal.rules'")
    p.add_argument("--level", choices=sorted(EXERCISES), default="goal",
                   help="the exercise: goal (default), avoid or follow-wall")
    p.add_argument("--world", type=file_name, help="world TOML file (default: the built-in open "
                   "arena for --level goal, the built-in empty box for the others)")
    p.add_argument("--goals", nargs="+", type=number_list, metavar="X,Y[,H]",
                   default=list(DEFAULT_GOALS),
                   help=f"goals relative to the start (default: {' '.join(DEFAULT_GOALS)})")
    add_robot_option(p, "every trial drives, on the twin")
    p.add_argument("--seeds", type=whole_number(1, "the number of seeds"), default=3,
                   help="seeds 0..N-1 per goal (default 3)")
    p.add_argument("--ideal", action="store_true", help="switch the twin's noise off")
    p.add_argument("--max-time", type=finite_number, default=None,
                   help="simulated seconds per trial (default 60; 120 for follow-wall)")
    p.add_argument("--avoid", type=file_name,
                   help="rule file for the avoid level (not with --level avoid)")
    p.add_argument("--options", type=file_name, help="options file")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                   help="processes in parallel (default: the number of cores)")
    p.add_argument("--csv", type=output_file, help="write every trial to this CSV file, and one "
                   "row per file to NAME.summary.csv beside it")
    p.add_argument("--report", type=output_file, metavar="OUT.html",
                   help="write a self-contained HTML report: the ranking, and per file "
                        "its results and a picture of its paths")
    p.add_argument("--logs", type=file_name, metavar="DIR",
                   help="keep every trial's run log under DIR (for exmor replay)")
    p.set_defaults(func=compare_command)


def compare_command(args: argparse.Namespace, out: TextIO | None = None,
                    err: TextIO | None = None) -> int:
    """Exit status: 0 when every file was ranked; 1 when some did not compile (the others
    are ranked); 2 for bad arguments or when no file compiles (nothing runs); 130 when
    Ctrl-C stopped the trials (what finished is ranked and written)."""
    out = out or sys.stdout
    err = err or sys.stderr
    try:
        return _compare(args, out, err)
    except KeyboardInterrupt:  # a second Ctrl-C, while the results were being written
        print("exmor compare: interrupted", file=err)
        return EXIT_INTERRUPTED


def _compare(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    exercise = EXERCISES[getattr(args, "level", "goal")]
    report = getattr(args, "report", None)
    logs = getattr(args, "logs", None)
    max_time = exercise.max_time if args.max_time is None else args.max_time
    try:
        goals = [Goal.parse(g) for g in args.goals]
    except ValueError as exc:
        print(f"exmor compare: --goals: {exc}", file=err)
        return EXIT_BAD_INPUT
    if args.seeds < 1 or max_time <= 0 or args.jobs < 1:
        print("exmor compare: --seeds, --max-time and --jobs must be positive", file=err)
        return EXIT_BAD_INPUT
    if exercise.name == "avoid" and args.avoid is not None:
        print("exmor compare: --avoid names the avoid level's file; with --level avoid the "
              "compared files are those", file=err)
        return EXIT_BAD_INPUT
    if report is not None and report.suffix.lower() not in (".html", ".htm"):
        print(f"exmor compare: --report {report}: the name must end in .html", file=err)
        return EXIT_BAD_INPUT
    try:
        check_places(output_places(args.csv, report, logs))
    except OutputPlaceError as exc:
        print(f"exmor compare: {exc}", file=err)
        return EXIT_BAD_INPUT
    try:
        options, options_path = read_options(args.options)
        options = choose_robot(options, getattr(args, "robot", None))
    except OptionsError as exc:
        print(f"exmor compare: {exc}", file=err)
        return EXIT_BAD_INPUT
    try:
        files = expand_arguments(args.files, _plugin_controllers())
        names = distinct_names(files)
    except (InputError, ValueError) as exc:
        print(f"exmor compare: {exc}", file=err)
        return EXIT_BAD_INPUT
    base = Experiment(level="goal", world=args.world, ideal=args.ideal, avoid_file=args.avoid,
                      max_time=max_time, options=options, options_path=options_path)
    # Check the world, the avoid file, every goal and every file before spending minutes
    # on runs.
    try:
        probe = build_session(base.with_(goal=goals[0], level=_level(exercise)),
                              check_goal=False)
    except ExperimentError as exc:
        print(f"exmor compare: {exc}", file=err)
        return EXIT_BAD_INPUT
    try:
        world = probe.link.world
        refused = [problem for goal in goals
                   if (problem := twin_goal_problem(probe.link, base, goal)) is not None]
    finally:
        probe.close()
    for problem in refused if exercise.has_goals else ():
        print(f"exmor compare: --goals: {problem}", file=err)
    for goal in goals if exercise.has_goals else ():
        if (at_start := goal_at_start(goal, options.goal.distance_tolerance)) is not None:
            print(f"exmor compare: --goals: warning: {at_start}", file=err)
    if refused and exercise.has_goals:
        return EXIT_BAD_INPUT
    checks = mark_same_programs([check_file(base, exercise, file) for file in files], names,
                                base, exercise)
    for check in checks:
        for error in check.errors:
            print(f"exmor compare: {error}", file=err)
        if check.level_warning:
            print(f"exmor compare: {check.level_warning}", file=err)
    broken = sum(not check.compiles for check in checks)
    per_file: list[Goal | None] = list(goals) if exercise.has_goals else [None]
    with ExitStack() as stack:
        if not getattr(args, "verbose", False):
            # Each stall is told in its trial's reason (table notes, CSV, report): in the
            # middle of the progress lines, hundreds of them would only bury it.
            stack.enter_context(_quiet(logging.getLogger(stalls.__name__)))
        if logs is None and report is not None:  # the report draws the paths from logs
            logs = Path(stack.enter_context(tempfile.TemporaryDirectory(prefix="exmor-")))
        trials = [Trial(check.path, g, s, log_path(logs, name, g, s) if logs else None)
                  for name, check in zip(names, checks) if check.compiles
                  for g in per_file for s in range(args.seeds)]
        interrupted = False
        results: list[TrialResult] = []
        if trials:
            try:
                results = run_trials(trials, base, min(args.jobs, len(trials)), progress=err,
                                     exercise=exercise)
            except Interrupted as stop:
                results, interrupted = stop.results, True
                print(f"exmor compare: interrupted (Ctrl-C) after {len(results)} of "
                      f"{len(trials)} trials; ranking those", file=err)
        entries = standings(checks, names, results, exercise)
        robot = options.robot.profile
        print(format_table(entries, exercise), file=out)
        if robot.name != DEFAULT_ROBOT:  # a Khepera I's table stays as it always was
            print(f"\non the {robot.title} twin ({robot.name})", file=out)
        if interrupted:
            print(f"\npartial: Ctrl-C after {len(results)} of {len(trials)} trials", file=out)
        try:
            if args.csv:
                write_csvs(args.csv, results, entries, exercise, robot)
            if report is not None:
                write_report(report, entries, results, ReportSettings(
                    exercise, world, world.name if args.world is None else str(args.world),
                    [(g.x, g.y) for g in goals], list(args.goals), args.seeds, args.ideal,
                    max_time, len(trials), interrupted, robot))
        except OSError as exc:
            print(f"exmor compare: cannot write {exc.filename}: {exc.strerror or exc}",
                  file=err)
            return EXIT_INTERRUPTED if interrupted else EXIT_FAILED
    if interrupted:
        return EXIT_INTERRUPTED
    if broken == len(checks):
        return EXIT_BAD_INPUT
    return EXIT_FAILED if broken else EXIT_DONE


def output_places(csv: Path | None, report: Path | None,
                  logs: Path | None) -> list[OutputPlace]:
    """What compare writes, checked before minutes of trials."""
    places = []
    if csv is not None:
        trials = OutputPlace("--csv", csv, kind=TRIALS_TABLE)
        places += [trials, derived(trials, summary_path(csv), "per-file summary", FILES_SUMMARY)]
    if report is not None:
        places.append(OutputPlace("--report", report, kind=COMPARE_REPORT))
    if logs is not None:
        places.append(OutputPlace("--logs", logs, folder=True))
    return places


class _quiet:
    """Raise a logger to warnings for a while."""

    def __init__(self, logger: logging.Logger) -> None:
        self.logger = logger
        self.level = logger.level

    def __enter__(self) -> None:
        self.logger.setLevel(logging.WARNING)

    def __exit__(self, *exc: object) -> None:
        self.logger.setLevel(self.level)


def _level(exercise: Exercise) -> str:
    """The level a trial of the exercise stacks (it decides the built-in world)."""
    return "goal" if exercise.has_goals else "forward"


def _plugin_controllers() -> tuple[str, ...]:
    from exmor.behaviours.registry import ENTRY_POINT_CONTROLLERS, registered_names

    return registered_names(ENTRY_POINT_CONTROLLERS)
