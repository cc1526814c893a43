"""The run log: one CSV row per tick, streamed to disk, and a JSON file of the settings.

Rows are written as the run goes, so the log is complete up to the last tick even when a
run ends badly, and memory does not grow with the run. The JSON file beside the CSV
(`run.csv` -> `run.json`) records how the run was made (world, seed, files, options) and,
once it has ended, its result; it is written atomically. Files move and change after a
run, so the settings also carry their content: the twin's world as TOML, the whole
options file and the text of every controller file, and the folder the run was started
from (a relative path in an older log is looked for there). An exploring run also streams
`run.sectors.jsonl`: a JSON line (`{"t": s, "picture": ...}`) each time its sectors, phase
or target change, so that a replay can draw the sectors as they were.

Rows go to disk in whole lines (every 50 ticks, through the system call itself), so a
disk that fills up never leaves half a row: a write that fails part way is cut back to
the last whole row, and `LogWriteFailed` says which file and how many rows are good.
"""

from __future__ import annotations

import csv
import errno
import io
import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from exmor.atomic import write_bytes_atomically, write_text_atomically
from exmor.output_places import holds_earlier_output
from exmor.session.records import RunResult, TickRecord

SENSORS = range(8)
COLUMNS = (
    ["tick", "time"]
    + [f"raw{i}" for i in SENSORS]
    + [f"ir{i}" for i in SENSORS]
    + [f"amb{i}" for i in SENSORS]
    + ["x", "y", "heading", "true_x", "true_y", "true_heading",
       "v", "phi", "left", "right", "level", "fired", "stall", "visited",
       "goal_x", "goal_y", "goal_heading"]
)
OPTIONAL_COLUMNS = ("stall", "visited", "goal_x", "goal_y", "goal_heading")
"""Columns that logs written before them lack; a replay reads such logs all the same."""


def _num(value: float | None, digits: int = 2) -> str:
    if value is None:
        return ""
    if math.isinf(value):
        return "inf"
    return f"{value:.{digits}f}"


def sectors_path(log: Path) -> Path:
    """Where the sector log of the run log `log` (run.csv) lies: run.sectors.jsonl."""
    return log.with_name(log.stem + ".sectors.jsonl")


def carried_settings(settings: Mapping[str, Any], *, world: Any = None, options: Any = None,
                     programs: Mapping[str, Path] | None = None) -> dict[str, Any]:
    """`settings` with what a replay needs after the files have moved: the folder the run
    was started from (`cwd`), the twin's world as TOML (`world_toml`: a World with
    `to_toml`; None on a robot), the whole options file (`options_toml`) and, per level,
    the controller file's name and text (`programs`; a plugin's controller has no file)."""
    from exmor.session.options import dump_options

    carried = dict(settings)
    carried["cwd"] = os.getcwd()
    carried["world_toml"] = world.to_toml() if world is not None else None
    carried["options_toml"] = dump_options(options) if options is not None else None
    texts = {}
    for level, source in (programs or {}).items():
        try:
            texts[level] = {"file": str(source),
                            "text": Path(source).read_text(encoding="utf-8")}
        except (OSError, UnicodeDecodeError):
            continue  # a plugin's controller name, or a file gone since it was loaded
    carried["programs"] = texts
    return carried


class LogWriteFailed(Exception):
    """A file of the run log could not be written (a full disk, a failing one); the
    message names the file and says how much of it is good."""


_REASONS = {errno.ENOSPC: "the disk is full", errno.EDQUOT: "the disk quota is used up",
            errno.EFBIG: "the file reached the largest size allowed",
            errno.EROFS: "the disk became read-only", errno.EIO: "the disk failed (EIO)"}


def write_problem(exc: OSError) -> str:
    """An OSError of a write, in words ("the disk is full")."""
    return _REASONS.get(exc.errno, f"it cannot be written ({exc.strerror or exc})")


class _WholeLines:
    """A file written in whole lines: lines wait in memory until `flush`, which writes
    them with the system call itself and, when a write fails part way, cuts the file back
    to the last whole line, so a full disk never leaves half a row."""

    def __init__(self, path: Path, what: str) -> None:
        self.path = path
        self.what = what  # "rows", "lines": in messages
        self.count = 0  # whole lines on disk
        self.failure: str | None = None
        self.error: OSError | None = None  # the write's own error, once one failed
        self._pending: list[str] = []
        self._pending_count = 0
        self._good = 0  # bytes on disk, all whole lines
        self._fd: int | None = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)

    def add(self, line: str, *, counted: bool = True) -> None:
        self._pending.append(line)
        self._pending_count += counted

    def flush(self) -> None:
        """LogWriteFailed (once; later calls do nothing) when the lines cannot be written."""
        if self._fd is None or not self._pending:
            return
        data = "".join(self._pending).encode("utf-8")
        written = 0
        try:
            while written < len(data):
                written += os.write(self._fd, data[written:])
        except OSError as exc:
            self._fail(exc, written)
        self._good += len(data)
        self.count += self._pending_count
        self._pending, self._pending_count = [], 0

    def _fail(self, exc: OSError, written: int) -> None:
        self.error = exc
        cut = ""
        if written:
            try:
                os.ftruncate(self._fd, self._good)
            except OSError:
                cut = "; the line after them may be cut short"
        self.close()
        lost = self._pending_count
        self._pending, self._pending_count = [], 0
        self.failure = (f"{self.path}: {write_problem(exc)} after {self.count} {self.what}; "
                        f"those {self.what} are complete{cut}"
                        + (f" ({lost} more were not written)" if lost else ""))
        raise LogWriteFailed(self.failure) from exc

    def move_to(self, path: Path) -> None:
        """Put the file written so far in `path`'s place and write on there (closed and
        opened again around the move: Windows renames no open file)."""
        self.flush()
        self.close()
        os.replace(self.path, path)
        self.path = path
        self._fd = os.open(path, os.O_WRONLY | os.O_APPEND)

    def discard(self) -> None:
        self.close()
        try:
            os.remove(self.path)
        except OSError:
            pass

    @property
    def closed(self) -> bool:
        return self._fd is None

    def close(self) -> None:
        if self._fd is not None:
            fd, self._fd = self._fd, None
            try:
                os.close(fd)
            except OSError:
                pass


class RunLog:
    """Writes `path` (CSV) and its JSON sidecar.

    When a write fails (a full disk) the file is left with its whole rows, `failures`
    says which file and how many rows are good, and LogWriteFailed tells the session,
    which stops the robot and ends the run; the sidecar records the failure, and when
    the sidecar itself cannot be written that too is in `failures`."""

    FLUSH_EVERY = 50

    def __init__(self, path: str | Path, settings: dict[str, Any]) -> None:
        self.path = Path(path)
        self.meta_path = self.path.with_suffix(".json")
        self.sectors_path = sectors_path(self.path)
        self._sectors: _WholeLines | None = None  # the sector log, opened at the first picture
        self.settings = settings
        self.rows = 0
        self.result: RunResult | None = None
        self.failures: list[str] = []
        self.path.parent.mkdir(parents=True, exist_ok=True)
        # An earlier log at the path is replaced only once this run has a tick to show: a
        # run that fails before it (a wrong baud rate) wrote a header over 4 rows, and a
        # sidecar over theirs. Until then the rows go to a hidden file beside it.
        self.kept_earlier = False  # the run ended with no tick, and the earlier log stays
        self._placed = not holds_earlier_output(self.path)
        writing = self.path if self._placed else self.path.with_name(
            f".{self.path.name}.{os.getpid()}.part")
        self._file = _WholeLines(writing, "rows")
        self._line = io.StringIO()
        self._csv = csv.writer(self._line)
        self._add_row(COLUMNS, counted=False)
        try:
            self._file.flush()
        except LogWriteFailed:  # not even the header: refused before the run, nothing lost
            if not self._placed:
                self._file.discard()
            raise self._file.error from None
        if self._placed:
            self._write_meta(None)

    def _place(self) -> None:
        """The first tick: the log (and its sidecar) take the earlier one's place."""
        self._placed = True
        try:
            self._file.move_to(self.path)
            self._write_meta(None)
        except OSError as exc:  # the earlier log stays, or the new one in its place
            if self._file.path != self.path:
                self._file.discard()  # not moved: the hidden file goes, the earlier log stays
            else:
                self._file.close()
            self.failures.append(f"{self.path}: {write_problem(exc)}")
            raise LogWriteFailed(self.failures[-1]) from exc

    def _add_row(self, row: list[Any], *, counted: bool = True) -> None:
        self._line.seek(0)
        self._line.truncate()
        self._csv.writerow(row)
        self._file.add(self._line.getvalue(), counted=counted)

    def write(self, record: TickRecord) -> None:
        """One row; LogWriteFailed when the log cannot be written any more."""
        if self._file.closed:
            return
        if not self._placed:
            self._place()
        p, t = record.pose, record.true_pose
        row = [record.tick, f"{record.time:.4f}"]
        row += record.raw
        row += [_num(d, 1) for d in record.distances]
        row += record.ambient
        row += [_num(p.x), _num(p.y), _num(math.degrees(p.heading))]
        if t is None:
            row += ["", "", ""]
        else:
            row += [_num(t.x), _num(t.y), _num(math.degrees(t.heading))]
        row += [_num(record.command.v), _num(record.command.phi), *record.wheels,
                record.level or "", record.fired or "", record.stall or "",
                "|".join(record.visited)]
        goal = record.goal
        if goal is None:
            row += ["", "", ""]
        else:
            row += [_num(goal.x), _num(goal.y), _num(goal.heading_deg)]
        self._add_row(row)
        self.rows += 1
        if self.rows % self.FLUSH_EVERY == 0:
            self._flush(self._file)

    def write_exploration(self, time: float, picture: Any) -> None:
        """One line of the sector log: the exploration's picture (an object with `to_json`)
        from `time` on. LogWriteFailed when it cannot be written."""
        if self._sectors is None:
            try:
                self._sectors = _WholeLines(self.sectors_path, "lines")
            except OSError as exc:
                self.failures.append(f"{self.sectors_path}: {write_problem(exc)}")
                raise LogWriteFailed(self.failures[-1]) from exc
        if self._sectors.closed:
            return
        line = {"t": round(time, 4), "picture": picture.to_json()}
        self._sectors.add(json.dumps(line, separators=(",", ":")) + "\n")
        self._flush(self._sectors)

    def _flush(self, lines: _WholeLines) -> None:
        try:
            lines.flush()
        except LogWriteFailed as exc:
            self.failures.append(str(exc))
            raise

    @property
    def rows_on_disk(self) -> int:
        return self._file.count

    def finish(self, result: RunResult) -> None:
        """Write what is left and the sidecar with the result (and any failure in its
        `write_failures`); never raises: what failed is in `failures`. A run with no
        tick leaves an earlier log and its sidecar as they were (`kept_earlier`)."""
        self.result = result
        if not self._placed:
            self._file.discard()
            self.kept_earlier = True
            result.extra.setdefault("kept", []).append(str(self.path))
            return
        for lines in (self._file, self._sectors):
            if lines is None:
                continue
            try:
                self._flush(lines)
            except LogWriteFailed:
                pass
            lines.close()
        if self.failures:
            result.extra.setdefault("write_failures", []).extend(self.failures)
        try:
            self._write_meta(result)
        except OSError as exc:
            failure = f"{self.meta_path}: the result could not be written: {write_problem(exc)}"
            self.failures.append(failure)
            result.extra.setdefault("write_failures", []).append(failure)

    def save_copy(self, target: str | Path) -> Path:
        """Copy the log as it is now (every row written so far) to `target` (.csv), with
        its JSON sidecar; both written atomically. Returns the CSV's path."""
        target = Path(target)
        if target.suffix.lower() != ".csv":
            target = target.with_name(target.name + ".csv")
        if target.resolve() == self.path.resolve():
            raise ValueError(f"{target} is the log being written: choose another name")
        for lines in (self._file, self._sectors):
            if lines is not None:
                try:
                    self._flush(lines)
                except LogWriteFailed:
                    pass  # the copy holds the whole rows on disk; the run hears of it
        target.parent.mkdir(parents=True, exist_ok=True)
        write_bytes_atomically(target, self._file.path.read_bytes())
        if self._sectors is not None:
            write_bytes_atomically(sectors_path(target), self.sectors_path.read_bytes())
        data = {"log": target.name, "columns": COLUMNS, "settings": self.settings,
                "result": None if self.result is None else self.result.to_json()}
        write_text_atomically(target.with_suffix(".json"), json.dumps(data, indent=2) + "\n")
        return target

    def _write_meta(self, result: RunResult | None) -> None:
        data = {"log": self.path.name, "columns": COLUMNS, "settings": self.settings,
                "result": None if result is None else result.to_json()}
        write_text_atomically(self.meta_path, json.dumps(data, indent=2) + "\n")
