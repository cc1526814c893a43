"""The report of `exmor compare` a teacher hands back (`--report OUT.html`).

One self-contained HTML file (inline style and SVG, nothing fetched), so that it opens in
any browser and survives being mailed: the ranking with one row per student and a cell per
goal, then per student a picture of every path the robot took (read back from the
trials' run logs), each trial's result and why it failed, a wrong `level:` header and,
for a file that does not compile, its first errors. Every string a student controls (file
names, error messages quoting the file) is escaped.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from html import escape
from pathlib import Path

from exmor.atomic import write_text_atomically
from exmor.khepera.profiles import KHEPERA_1, RobotProfile
from exmor.khepera.twin.world import World
from exmor.session.compare_exercise import Exercise
from exmor.session.compare_picture import DrawnTrial, arena_svg
from exmor.session.compare_ranking import Entry, same_program
from exmor.session.compare_trials import TrialResult
from exmor.session.replay import Recording, ReplayError

STYLE = """
body { font-family: sans-serif; margin: 1.5em; color: #222; max-width: 70em; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
h2 { font-size: 1.2em; margin-top: 1.5em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.05em; margin: 0 0 0.4em 0; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
th { background: #f0f0f0; }
td.name, th.name, td.text { text-align: left; }
td.ok { background: #e3f4e6; } td.some { background: #fff4d6; } td.none { background: #fbe1e1; }
.settings { color: #555; }
.partial { background: #fff4d6; border: 1px solid #e0b000; padding: 0.5em; }
.warning { color: #8a5a00; } .error { color: #b00020; }
pre { background: #f7f7f7; padding: 0.4em; white-space: pre-wrap; }
section.student { margin: 1.2em 0; padding-top: 0.6em; border-top: 1px solid #eee; }
.row { display: flex; gap: 1.2em; align-items: flex-start; flex-wrap: wrap; }
.legend { font-size: 0.85em; color: #555; }
"""


@dataclass(frozen=True)
class ReportSettings:
    """What the report says about how the comparison was run."""

    exercise: Exercise
    world: World
    world_name: str
    goals: Sequence[tuple[float, float]]  # start frame, the goal exercise only
    goal_texts: Sequence[str]
    seeds: int
    ideal: bool
    max_time: float
    total_trials: int
    interrupted: bool = False
    robot: RobotProfile = KHEPERA_1  # the robot every trial drove


def _e(text: object) -> str:
    return escape(str(text), quote=True)


def _cell_class(ok: int, n: int) -> str:
    return "ok" if n and ok == n else ("none" if ok == 0 else "some")


def _columns(settings: ReportSettings) -> list[str]:
    """The ranking's per-condition columns: each goal, or each seed without goals."""
    if settings.exercise.has_goals:
        return list(settings.goal_texts)
    return [f"seed {s}" for s in range(settings.seeds)]


def _condition(result: TrialResult, exercise: Exercise) -> str:
    return result.goal if exercise.has_goals else f"seed {result.seed}"


def _true_path(result: TrialResult) -> tuple[tuple[float, float], ...]:
    """The twin's true path from the trial's run log; () when there is none to read."""
    if not result.log:
        return ()
    try:
        recording = Recording.load(result.log)
    except (ReplayError, OSError):
        return ()
    return tuple(recording.true_path_until(len(recording.records)))


def _ranking_table(entries: list[Entry], results: list[TrialResult],
                   settings: ReportSettings) -> str:
    exercise = settings.exercise
    columns = _columns(settings)
    head = ["#", "student", exercise.success]
    if not exercise.by_path:
        head.append("mean time")
    head += ["rules", "mean path", "contacts"]
    if exercise.has_goals:
        head.append("left to goal")
    rows = ["<table><tr>" + "".join(
        f'<th class="name">{_e(h)}</th>' if h == "student" else f"<th>{_e(h)}</th>"
        for h in head) + "".join(f"<th>{_e(c)}</th>" for c in columns) + "</tr>"]
    for e in entries:
        name = (f'<td class="name"><a href="#s{entries.index(e) + 1}">{_e(e.name)}</a>'
                + (' <span class="warning" title="level header">!</span>'
                   if e.check.level_warning else "") + "</td>")
        t = e.ranking
        if t is None:
            span = len(head) - 2 + len(columns)
            rows.append(f"<tr><td>-</td>{name}<td class=\"text none\" colspan=\"{span}\">"
                        f"{_e(e.status)}</td></tr>")
            continue
        cells = [f"<td>{e.place}</td>", name,
                 f'<td class="{_cell_class(t.reached, t.trials)}">{t.reached}/{t.trials}</td>']
        if not exercise.by_path:
            cells.append(f"<td>{_num(t.mean_time, 2, ' s')}</td>")
        cells += [f"<td>{t.rules}</td>", f"<td>{_num(t.mean_path, 0, ' mm')}</td>",
                  f"<td>{t.collisions}</td>"]
        if exercise.has_goals:
            cells.append(f"<td>{_num(t.mean_distance, 0, ' mm')}</td>")
        mine = [r for r in results if r.file == str(e.check.path)]
        for column in columns:
            here = [r for r in mine if _condition(r, exercise) == column]
            ok = sum(r.reached for r in here)
            if not here:
                cells.append("<td>-</td>")
                continue
            cells.append(f'<td class="{_cell_class(ok, len(here))}">{ok}/{len(here)}</td>')
        rows.append("<tr>" + "".join(cells) + "</tr>")
    rows.append("</table>")
    return "\n".join(rows)


def _num(value: float | None, digits: int, unit: str) -> str:
    return "-" if value is None else f"{value:.{digits}f}{unit}"


def _student(index: int, e: Entry, results: list[TrialResult],
             settings: ReportSettings) -> str:
    exercise = settings.exercise
    place = f"{e.place}. " if e.place else ""
    out = [f'<section class="student" id="s{index}">',
           f"<h3>{place}{_e(e.name)}</h3>",
           f'<p class="settings">{_e(e.check.path)}</p>']
    if e.check.level_warning:
        out.append(f'<p class="warning">{_e(e.check.level_warning)}</p>')
    if e.check.same_as:
        out.append(f'<p class="warning">{_e(same_program(e.check.same_as))}</p>')
    if not e.check.compiles:
        out.append(f'<p class="error">{_e(e.status)}; its first errors:</p>')
        out.append("<pre>" + _e("\n".join(e.check.first_errors)) + "</pre>")
        out.append("</section>")
        return "\n".join(out)
    mine = [r for r in results if r.file == str(e.check.path)]
    if not mine:
        out.append(f"<p>{_e(e.status)}</p></section>")
        return "\n".join(out)
    drawn = [DrawnTrial(_true_path(r), r.reached) for r in mine]
    picture = arena_svg(settings.world, drawn, settings.goals if exercise.has_goals else (),
                        title=f"paths of {e.name}")
    head = (["goal"] if exercise.has_goals else []) + ["seed", "result", "time", "path"]
    if exercise.has_goals:
        head.append("left to goal")
    head.append("why it failed")
    table = ["<table><tr>" + "".join(f"<th>{_e(h)}</th>" for h in head[:-1])
             + f'<th class="name">{_e(head[-1])}</th></tr>']
    for r in mine:
        cells = [f"<td>{_e(r.goal)}</td>"] if exercise.has_goals else []
        verdict = exercise.success if r.reached else "failed"
        cells += [f"<td>{r.seed}</td>",
                  f'<td class="{"ok" if r.reached else "none"}">{_e(verdict)}</td>',
                  f"<td>{r.time:.2f} s</td>", f"<td>{r.path_length:.0f} mm</td>"]
        if exercise.has_goals:
            cells.append(f"<td>{_num(r.distance, 0, ' mm')}</td>")
        cells.append(f'<td class="text">{_e(r.reason)}</td>')
        table.append("<tr>" + "".join(cells) + "</tr>")
    table.append("</table>")
    out.append(f'<div class="row"><div>{picture}<div class="legend">green: '
               f'{_e(exercise.success)}, red: failed (dot: where it ended)'
               + (", blue crosses: the goals" if exercise.has_goals else "")
               + ", black: the start</div></div>"
               f'<div>{"".join(table)}</div></div>')
    out.append("</section>")
    return "\n".join(out)


def report_html(entries: list[Entry], results: list[TrialResult],
                settings: ReportSettings) -> str:
    """The whole report as one HTML document."""
    exercise = settings.exercise
    title = f"exmor compare: the {exercise.name} exercise on the {settings.robot.title}"
    lines = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
             f"<title>{_e(title)}</title><style>{STYLE}</style></head><body>",
             f"<h1>{_e(title)}</h1>"]
    if settings.interrupted:
        lines.append(f'<p class="partial"><strong>Partial report:</strong> the comparison '
                     f"was interrupted (Ctrl-C) after {len(results)} of "
                     f"{settings.total_trials} trials; only those are counted.</p>")
    described = [f"{len(entries)} files",
                 f"robot: {settings.robot.title} ({settings.robot.name})",
                 f"world: {settings.world_name}",
                 f"{settings.seeds} seed{'s' if settings.seeds != 1 else ''} per "
                 + ("goal" if exercise.has_goals else "file"),
                 "noise off" if settings.ideal else "noise on",
                 f"at most {settings.max_time:g} s per trial"]
    if exercise.has_goals:
        described.insert(3, "goals: " + " ".join(settings.goal_texts))
    lines.append(f'<p class="settings">{_e("; ".join(described))}</p>')
    lines.append("<h2>Ranking</h2>")
    lines.append(_ranking_table(entries, results, settings))
    lines.append("<h2>Students</h2>")
    for index, e in enumerate(entries, 1):
        lines.append(_student(index, e, results, settings))
    lines.append("</body></html>")
    return "\n".join(lines) + "\n"


def write_report(path: Path, entries: list[Entry], results: list[TrialResult],
                 settings: ReportSettings) -> None:
    write_text_atomically(path, report_html(entries, results, settings))
