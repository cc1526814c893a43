"""The ranking of `exmor compare`: the trials summed up per file, the files in order, and
the table printed on stdout.

Every compared file gets a row: the ranked ones in order, then those that did not compile
(with their first errors under the table) and those no trial of which finished before a
Ctrl-C. A file whose `level:` header names another level is marked `!` and explained
under the table.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from exmor.session.compare_checks import FileCheck
from exmor.session.compare_exercise import EXERCISES, Exercise
from exmor.session.compare_trials import TrialResult

NOT_COMPILED = "does not compile"
NOT_RUN = "not run (interrupted)"


@dataclass
class Ranking:
    file: str
    rules: int
    trials: int
    reached: int
    mean_time: float | None  # over the trials that reached the goal
    mean_path: float | None
    collisions: int
    mean_distance: float | None = None  # mm to the goal at the end, over all trials
    errors: tuple[str, ...] = ()  # the messages of its trials that ended in an error

    @property
    def success(self) -> float:
        return self.reached / self.trials if self.trials else 0.0


def _mean(values: list[float]) -> float | None:
    return sum(values) / len(values) if values else None


def rank(results: list[TrialResult],
         exercise: Exercise = EXERCISES["goal"]) -> list[Ranking]:
    """Best first: most successful trials, then the least mean time of those (or, for
    avoid, the longest mean path of all trials), then (goal) the least mean distance left
    to the goal, then fewest rules."""
    by_file: dict[str, list[TrialResult]] = {}
    for r in results:
        by_file.setdefault(r.file, []).append(r)
    table = []
    for file, rows in by_file.items():
        ok = [r for r in rows if r.reached]
        measured = rows if exercise.by_path else ok
        table.append(Ranking(
            file, max(r.rules for r in rows), len(rows), len(ok),
            _mean([r.time for r in ok]), _mean([r.path_length for r in measured]),
            sum(r.collisions for r in rows),
            _mean([r.distance for r in rows if r.distance is not None]),
            tuple(r.error for r in rows if r.error)))
    inf = float("inf")
    if exercise.by_path:
        table.sort(key=lambda t: (-t.success, -(t.mean_path or 0.0), t.rules, t.file))
    else:
        table.sort(key=lambda t: (-t.success, t.mean_time if t.mean_time is not None else inf,
                                  t.mean_distance if t.mean_distance is not None else inf,
                                  t.rules, t.file))
    return table


@dataclass(frozen=True)
class Entry:
    """One compared file as the table, the summary CSV and the report show it."""

    name: str  # the shortest path tail that tells it apart (compare_names)
    check: FileCheck
    ranking: Ranking | None = None  # None: it did not compile, or no trial finished
    place: int | None = None  # 1 = best; None when not ranked

    @property
    def status(self) -> str:
        if not self.check.compiles:
            return NOT_COMPILED
        return "ranked" if self.ranking is not None else NOT_RUN


def standings(checks: list[FileCheck], names: list[str], results: list[TrialResult],
              exercise: Exercise) -> list[Entry]:
    """Every file: the ranked in order, then the broken and the unrun in the order given."""
    by_file = {str(check.path): (name, check) for name, check in zip(names, checks)}
    entries = [Entry(*by_file[t.file], t, place)
               for place, t in enumerate(rank(results, exercise), 1)]
    ranked = {e.check.path for e in entries}
    entries += [Entry(name, check) for name, check in zip(names, checks)
                if check.path not in ranked]
    return entries


def same_program(first: str) -> str:
    """The note of a file whose program is `first`'s."""
    return (f"the same program as {first} (one decision tree: only comments, layout, rule "
            "numbers or the order of assignments differ)")


def format_table(entries: list[Entry], exercise: Exercise = EXERCISES["goal"]) -> str:
    """The ranking as text, then the notes: wrong level headers, first errors, trials
    stopped by an error. The avoid
    exercise runs to its time limit, so it shows no time: its measure is the mean path."""
    timed = not exercise.by_path
    width = max([34] + [len(e.name) + 2 for e in entries])
    header = (f"{'#':>2}  {'file':<{width}} {exercise.success:>10} "
              + (f"{'mean time':>10} " if timed else "")
              + f"{'rules':>5} {'path':>8} {'collisions':>10}")
    lines = [header, "-" * len(header)]
    notes = []
    for e in entries:
        flagged = e.name + (" !" if e.check.level_warning else "")
        if e.check.level_warning:
            notes.append(f"! {e.name}: {e.check.level_warning.split(': warning: ', 1)[-1]}")
        if e.check.same_as:
            notes.append(f"= {e.name}: {same_program(e.check.same_as)}")
        t = e.ranking
        if t is None:
            lines.append(f"{'-':>2}  {flagged:<{width}} {e.status}")
            if not e.check.compiles:
                notes.append(f"{e.name} does not compile:")
                notes += [f"  {error}" for error in e.check.first_errors]
                if len(e.check.errors) > len(e.check.first_errors):
                    more = len(e.check.errors) - len(e.check.first_errors)
                    notes.append(f"  … and {more} more")
            continue
        if t.errors:  # the row's figures alone would not say why (and "no contact 0/1")
            first = t.errors[0].splitlines()[0]
            notes.append(f"{e.name}: {len(t.errors)} of {t.trials} trial"
                         f"{'s' if t.trials != 1 else ''} stopped by an error: {first}")
        time = f"{t.mean_time:.2f} s" if t.mean_time is not None else "-"
        path = f"{t.mean_path:.0f} mm" if t.mean_path is not None else "-"
        lines.append(f"{e.place:>2}  {flagged:<{width}} {t.reached:>5}/{t.trials:<4} "
                     + (f"{time:>10} " if timed else "")
                     + f"{t.rules:>5} {path:>8} {t.collisions:>10}")
    if notes:
        lines += [""] + notes
    return "\n".join(lines)


def display_name(entries: list[Entry], file: str) -> str:
    """The table's name of the file a trial ran (its path as given)."""
    for e in entries:
        if str(e.check.path) == file:
            return e.name
    return Path(file).name
