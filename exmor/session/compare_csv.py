"""The CSV files of `exmor compare`: one row per trial (`--csv OUT.csv`) and, beside it,
one row per student (`OUT.summary.csv`), for a spreadsheet of marks.

Numbers are plain (no units), empty where there is none; both files are written
atomically, so a Ctrl-C never leaves half a file. A robot other than the Khepera I adds
the columns `robot` and `robot_title` at the end of every row (robot_choice.py).
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

from exmor.atomic import write_text_atomically
from exmor.khepera.profiles import KHEPERA_1, RobotProfile
from exmor.session.compare_exercise import EXERCISES, Exercise
from exmor.session.compare_ranking import Entry, display_name
from exmor.session.compare_trials import TrialResult
from exmor.session.robot_choice import robot_columns


def summary_path(trials_csv: Path) -> Path:
    """Where the per-student summary of `trials.csv` goes: `trials.summary.csv`."""
    return trials_csv.with_name(trials_csv.stem + ".summary.csv")


def _number(value: float | None, digits: int) -> str:
    return "" if value is None else f"{value:.{digits}f}"


def trials_csv_text(results: list[TrialResult], exercise: Exercise = EXERCISES["goal"],
                    entries: list[Entry] | None = None,
                    robot: RobotProfile = KHEPERA_1) -> str:
    header, robot_values = robot_columns(robot)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["file", "goal", "seed", exercise.success.replace(" ", "_"), "time",
                     "path_length", "collisions", "rules", "outcome", "error",
                     "final_distance", "reason", "name"] + header)
    for r in results:
        name = display_name(entries or [], r.file)
        writer.writerow([r.file, r.goal, r.seed, int(r.reached), f"{r.time:.3f}",
                         f"{r.path_length:.1f}", r.collisions, r.rules, r.outcome, r.error,
                         _number(r.distance, 1), r.reason, name] + robot_values)
    return buffer.getvalue()


def summary_csv_text(entries: list[Entry], exercise: Exercise = EXERCISES["goal"],
                     robot: RobotProfile = KHEPERA_1) -> str:
    success = exercise.success.replace(" ", "_")
    header, robot_values = robot_columns(robot)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["rank", "name", "file", "status", "trials", success, "success_rate",
                     "mean_time", "mean_path", "collisions", "rules", "mean_final_distance",
                     "level_warning", "errors"] + header)
    for e in entries:
        t = e.ranking
        common = [e.place or "", e.name, str(e.check.path), e.status]
        if t is None:
            numbers = [""] * 8
        else:
            numbers = [t.trials, t.reached, f"{t.success:.3f}", _number(t.mean_time, 3),
                       _number(t.mean_path, 1), t.collisions, t.rules,
                       _number(t.mean_distance, 1)]
        writer.writerow(common + numbers + [e.check.level_warning,
                                            " | ".join(e.check.first_errors)] + robot_values)
    return buffer.getvalue()


def write_csvs(path: Path, results: list[TrialResult], entries: list[Entry],
               exercise: Exercise = EXERCISES["goal"], robot: RobotProfile = KHEPERA_1) -> Path:
    """The per-trial CSV at `path` and the summary beside it; returns the summary's path."""
    write_text_atomically(path, trials_csv_text(results, exercise, entries, robot))
    summary = summary_path(path)
    write_text_atomically(summary, summary_csv_text(entries, exercise, robot))
    return summary
