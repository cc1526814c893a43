"""A recorded run's files read strictly: the CSV run log, its JSON sidecar and the sector log.

A damaged field is reported as FILE:LINE:COL, as the rule files report errors, rather than
shown as a wrong picture (`replay.py` puts what is read together).
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any

from exmor.behaviours.command import MotionCommand
from exmor.behaviours.explore.picture import ExplorePicture
from exmor.behaviours.percept import Goal, Pose
from exmor.session.records import TickRecord
from exmor.session.runlog import COLUMNS, OPTIONAL_COLUMNS, SENSORS
from exmor.text_file import NotUtf8Error, read_text

GOAL_COLUMNS = ("goal_x", "goal_y", "goal_heading")


class ReplayError(ValueError):
    """A log that cannot be replayed: "FILE:LINE:COL: ..." for a field, "FILE: ..." else."""


FARTHEST_MM = 1e7
"""No robot's run gets 10 km from its start, nor turns 10 million degrees of odometry."""


class _Row:
    """One CSV row's fields by column name, each failure naming its line and column."""

    def __init__(self, source: str, line: int, fields: list[str], where: dict[str, int]):
        self.source, self.line, self.fields, self.where = source, line, fields, where

    def fail(self, name: str, expected: str) -> ReplayError:
        text = self.fields[self.where[name]]
        return ReplayError(f"{self.source}:{self.line}:{self.where[name] + 1}: {name} should "
                           f"be {expected}, got {text!r}")

    def text(self, name: str) -> str:
        return self.fields[self.where[name]].strip()

    def whole(self, name: str) -> int:
        try:
            return int(self.text(name))
        except ValueError:
            raise self.fail(name, "a whole number") from None

    def number(self, name: str, *, inf: bool = False) -> float:
        try:
            value = float(self.text(name))
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) or (inf and value == math.inf)):
            raise self.fail(name, "a number of mm or inf" if inf else "a finite number")
        return value

    def pose(self, x: str, y: str, heading: str) -> Pose:
        for name in (x, y, heading):  # a position of 1e308 broke the replayed map
            if abs(self.number(name)) > FARTHEST_MM:
                raise self.fail(name, f"a number within ±{FARTHEST_MM:g} (mm or degrees)")
        return Pose(self.number(x), self.number(y), math.radians(self.number(heading)))

    def goal(self) -> Goal | None:
        """The tick's goal: empty for none, else x and y (mm) and a heading (degrees) or
        an empty heading (any)."""
        if "goal_x" not in self.where or not (self.text("goal_x") or self.text("goal_y")):
            return None
        heading = self.number("goal_heading") if self.text("goal_heading") else None
        return Goal(self.number("goal_x"), self.number("goal_y"), heading)

    def record(self) -> TickRecord:
        true_pose = None
        if any(self.text(n) for n in ("true_x", "true_y", "true_heading")):
            true_pose = self.pose("true_x", "true_y", "true_heading")
        visited = self.text("visited") if "visited" in self.where else ""
        return TickRecord(
            self.whole("tick"), self.number("time"),
            tuple(self.whole(f"raw{i}") for i in SENSORS),
            tuple(self.number(f"ir{i}", inf=True) for i in SENSORS),
            tuple(self.whole(f"amb{i}") for i in SENSORS),
            self.pose("x", "y", "heading"), true_pose,
            MotionCommand(self.number("v"), self.number("phi")),
            (self.whole("left"), self.whole("right")),
            self.text("level") or None, self.text("fired") or None,
            tuple(visited.split("|")) if visited else (),
            stall=(self.text("stall") or None) if "stall" in self.where else None,
            goal=self.goal())


def read_records(path: Path) -> tuple[tuple[TickRecord, ...], list[str]]:
    """The ticks, and the columns the header names. A log saved again by a spreadsheet
    ("CSV UTF-8" puts a BOM first) reads as the log it was."""
    try:
        text = read_text(path)
    except OSError as exc:
        raise ReplayError(f"{path}: cannot read the run log: {exc.strerror or exc}") from None
    except NotUtf8Error as exc:
        raise ReplayError(exc.message(str(path))) from None
    try:
        reader = csv.reader(io.StringIO(text, newline=""))
        header = next(reader, None)
        if header is None:
            raise ReplayError(f"{path}: the file is empty, not a run log")
        missing = [name for name in COLUMNS
                   if name not in header and name not in OPTIONAL_COLUMNS]
        if len(missing) == len(COLUMNS) - len(OPTIONAL_COLUMNS):
            raise ReplayError(f"{path}: no header: the first line should name the "
                              f"columns {','.join(COLUMNS)}")
        goal_columns = [name for name in GOAL_COLUMNS if name in header]
        if goal_columns:  # the three come together
            missing += [name for name in GOAL_COLUMNS if name not in header]
        if missing:
            raise ReplayError(f"{path}: the header lacks the column"
                              f"{'s' if len(missing) > 1 else ''} {', '.join(missing)}")
        where = {name: header.index(name) for name in COLUMNS if name in header}
        records = []
        for fields in reader:
            line = reader.line_num
            if not fields:
                continue  # a blank line (e.g. at the end) holds no tick
            if len(fields) != len(header):
                raise ReplayError(f"{path}:{line}:{min(len(fields), len(header)) + 1}: "
                                  f"expected {len(header)} fields, got {len(fields)}")
            records.append(_Row(str(path), line, fields, where).record())
        return tuple(records), header
    except csv.Error as exc:
        raise ReplayError(f"{path}: cannot read the run log: {exc}") from None


def read_sidecar(path: Path) -> dict[str, Any]:
    """The JSON beside the log; {} when there is none (the log alone still replays)."""
    if not path.exists():
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ReplayError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") \
            from None
    except RecursionError:
        raise ReplayError(f"{path}: not a run's sidecar: its JSON is nested too deep") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ReplayError(f"{path}: cannot read: {getattr(exc, 'strerror', None) or exc}") \
            from None
    if not isinstance(data, dict) or not isinstance(data.get("settings", {}), dict) \
            or not isinstance(data.get("result"), (dict, type(None))):
        raise ReplayError(f"{path}: expected an object with the run's settings and result")
    return data


def read_sector_log(path: Path) -> tuple[tuple[float, ExplorePicture], ...]:
    """The exploration's pictures by time; () when the run kept no sector log."""
    if not path.exists():
        return ()
    pictures: list[tuple[float, ExplorePicture]] = []
    try:
        with path.open(encoding="utf-8") as lines:
            for line, text in enumerate(lines, start=1):
                if not text.strip():
                    continue
                try:
                    data = json.loads(text)
                except json.JSONDecodeError as exc:
                    raise ReplayError(f"{path}:{line}:{exc.colno}: not valid JSON: {exc.msg}") \
                        from None
                except RecursionError:
                    raise ReplayError(f"{path}:{line}:1: not a picture: its JSON is nested "
                                      "too deep") from None
                t = data.get("t") if isinstance(data, dict) else None
                if isinstance(t, bool) or not isinstance(t, (int, float)) \
                        or not math.isfinite(t):
                    raise ReplayError(f"{path}:{line}:1: expected an object with a time `t` "
                                      "(s) and a `picture`")
                if pictures and t < pictures[-1][0]:
                    raise ReplayError(f"{path}:{line}:1: time {t} goes back from "
                                      f"{pictures[-1][0]}: the lines must be in time order")
                try:
                    pictures.append((float(t), ExplorePicture.from_json(data.get("picture"))))
                except ValueError as exc:
                    raise ReplayError(f"{path}:{line}:1: picture: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ReplayError(f"{path}: cannot read: {getattr(exc, 'strerror', None) or exc}") \
            from None
    return tuple(pictures)

