"""A recorded run read back: its records, paths and map at any tick (`exmor replay`).

The run log (`runlog.py`) is the only thing a past run leaves, so replaying reads it
strictly: a damaged field is reported as FILE:LINE:COL, as the rule files report errors,
rather than shown as a wrong picture. The map is not stored in the log; it is rebuilt by
feeding a fresh map the recorded percepts, the way the map level fed it during the run.
An exploring run's sectors come from its sector log (`run.sectors.jsonl`), when there is one.
The arena, the options and the controller texts come from the sidecar, which carries
them (`runlog.carried_settings`); an older log only names its world file, which is then
looked for beside the log and in the folder the run was started from.
"""

from __future__ import annotations

import bisect
import copy
import csv
import json
import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

from exmor.behaviours.command import MotionCommand
from exmor.behaviours.explore.level import ExplorePicture
from exmor.behaviours.percept import Goal, Pose
from exmor.khepera.twin.world import World
from exmor.khepera.twin.world_file import WorldError, load_world, parse_world
from exmor.language.text import split_lines
from exmor.maps import MapImage, MapSink
from exmor.rules.parser import parse as parse_rules
from exmor.rules.syntax import Rule
from exmor.session.link import BUILTIN_BOX, BUILTIN_OPEN_ARENA, builtin_world
from exmor.session.mapping import MapSettings
from exmor.session.options import Options, OptionsError, load_options, parse_options
from exmor.session.records import Outcome, TickRecord
from exmor.session.runlog import COLUMNS, OPTIONAL_COLUMNS, SENSORS, sectors_path

BUILTIN_WORLD = BUILTIN_BOX
GOAL_COLUMNS = ("goal_x", "goal_y", "goal_heading")


class ReplayError(ValueError):
    """A log that cannot be replayed: "FILE:LINE:COL: ..." for a field, "FILE: ..." else."""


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


def _read_records(path: Path) -> tuple[tuple[TickRecord, ...], list[str]]:
    """The ticks, and the columns the header names."""
    try:
        with path.open(newline="", encoding="utf-8") as file:
            reader = csv.reader(file)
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
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ReplayError(f"{path}: cannot read the run log: "
                          f"{getattr(exc, 'strerror', None) or exc}") from None


def _read_sidecar(path: Path) -> dict[str, Any]:
    """The JSON beside the log; {} when there is none (the log alone still replays)."""
    if not path.exists():
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ReplayError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") \
            from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ReplayError(f"{path}: cannot read: {getattr(exc, 'strerror', None) or exc}") \
            from None
    if not isinstance(data, dict) or not isinstance(data.get("settings", {}), dict) \
            or not isinstance(data.get("result"), (dict, type(None))):
        raise ReplayError(f"{path}: expected an object with the run's settings and result")
    return data


def _read_sector_log(path: Path) -> tuple[tuple[float, ExplorePicture], ...]:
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


def _looked_for(log: Path, settings: dict[str, Any], name: str) -> tuple[Path | None, list[Path]]:
    """A file the run named by `name`, if it is still on disk, and the folders it was looked
    for in: as named when absolute, else beside the log, in the folder the run was started
    from (`cwd`), and here."""
    named = Path(name).expanduser()
    if named.is_absolute():
        return (named if named.is_file() else None), [named.parent]
    cwd = settings.get("cwd")
    folders = [log.parent] + ([Path(cwd)] if isinstance(cwd, str) else []) + [Path.cwd()]
    folders = list(dict.fromkeys(folder.resolve() for folder in folders))
    return next((f / named for f in folders if (f / named).is_file()), None), folders


def _carried(log: Path, settings: dict[str, Any], key: str, parse: Any, error: type) -> Any:
    """The file text the sidecar carries under `key`, read by `parse`; None when it carries
    none. Bad content is a ReplayError at its line and column in that text."""
    sidecar = log.with_suffix(".json")
    text = settings.get(key)
    if text is None:
        return None
    if not isinstance(text, str):
        raise ReplayError(f"{sidecar}: settings.{key} should be a file's text, got "
                          f"{type(text).__name__}")
    try:
        return parse(text, source=f"{sidecar} (settings.{key})")
    except error as exc:
        raise ReplayError(str(exc)) from None


def _recorded_world(log: Path, settings: dict[str, Any]) -> tuple[World | None, str]:
    """The run's arena and, when there is none to draw, why ("" on a robot)."""
    sidecar = log.with_suffix(".json")
    carried = _carried(log, settings, "world_toml", parse_world, WorldError)
    if carried is not None:
        return carried, ""
    name = settings.get("world")
    if name is None:
        return None, ""  # a robot's run, or a log without its sidecar
    if not isinstance(name, str):
        raise ReplayError(f"{sidecar}: settings.world should be a world file's name, got "
                          f"{name!r}")
    if name in (BUILTIN_BOX, BUILTIN_OPEN_ARENA):
        return builtin_world("goal" if name == BUILTIN_OPEN_ARENA else None), ""
    if name.startswith("<"):
        return None, f"the arena {name} was made for the run and this log does not keep it"
    found, places = _looked_for(log, settings, name)
    if found is None:
        folders = ", ".join(str(folder) for folder in places)
        return None, f"the world file {name} is not found (looked in {folders})"
    try:
        return load_world(found), ""
    except (WorldError, OSError) as exc:
        return None, f"the world file cannot be read: {exc}"


def _recorded_options(log: Path, settings: dict[str, Any]) -> tuple[Options, str]:
    """The run's options (named values, goal tolerances, the robot's body) and, when they
    are only the defaults standing in for lost ones, why."""
    carried = _carried(log, settings, "options_toml", parse_options, OptionsError)
    if carried is not None:
        return carried, ""
    name = settings.get("options")
    if not isinstance(name, str):
        return Options(), ""  # the run used the defaults (or the log says nothing)
    found, _ = _looked_for(log, settings, name)
    if found is not None:
        try:
            return load_options(found), ""
        except OptionsError as exc:
            return Options(), (f"the options file {found} cannot be read ({exc}): the "
                               "default named values are shown")
    return Options(), f"the options file {name} is gone: the default named values are shown"


def _recorded_programs(log: Path, settings: dict[str, Any]) -> dict[str, tuple[str, str]]:
    """Per level, the controller file's name and text as the run read them."""
    programs = settings.get("programs") or {}
    if not isinstance(programs, dict) or not all(
            isinstance(p, dict) and isinstance(p.get("file"), str)
            and isinstance(p.get("text"), str) for p in programs.values()):
        raise ReplayError(f"{log.with_suffix('.json')}: settings.programs should map each "
                          "level to its controller's {\"file\": name, \"text\": text}")
    return {level: (p["file"], p["text"]) for level, p in programs.items()}


def _recorded_changes(log: Path, settings: dict[str, Any],
                      ) -> tuple[tuple[float, str, str, str], ...]:
    """The programs applied while the run went: (after time, level, file, text)."""
    changes = settings.get("program_changes") or []
    good = isinstance(changes, list) and all(
        isinstance(c, dict) and isinstance(c.get("after"), (int, float))
        and not isinstance(c.get("after"), bool) and all(
            isinstance(c.get(key), str) for key in ("level", "file", "text")) for c in changes)
    if not good:
        raise ReplayError(f"{log.with_suffix('.json')}: settings.program_changes should be a "
                          "list of {\"after\": seconds, \"level\", \"file\", \"text\"}")
    return tuple((float(c["after"]), c["level"], c["file"], c["text"]) for c in changes)


def _recorded_goal(log: Path, settings: dict[str, Any],
                   result: dict[str, Any] | None) -> Goal | None:
    """The goal the run was made with; for a window's run whose goal was clicked after the
    session was made, the one its result names."""
    goal, key = settings.get("goal"), "settings.goal"
    ended = (result or {}).get("goal")
    if goal is None and isinstance(ended, dict):
        goal, key = [ended.get("x"), ended.get("y"), ended.get("heading")], "result.goal"
    if goal is None:
        return None
    numbers = isinstance(goal, list) and len(goal) in (2, 3) and all(
        (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v))
        or (i == 2 and v is None) for i, v in enumerate(goal))
    if not numbers:
        raise ReplayError(f"{log.with_suffix('.json')}: {key} should be [x, y] or "
                          f"[x, y, heading] (mm, mm, degrees or null), got {goal!r}")
    return Goal(float(goal[0]), float(goal[1]),
                None if len(goal) < 3 or goal[2] is None else float(goal[2]))


@dataclass(frozen=True)
class Recording:
    """A run log and its sidecar, loaded whole (a slider jumps anywhere in the run)."""

    path: Path
    records: tuple[TickRecord, ...]
    settings: dict[str, Any]
    result: dict[str, Any] | None
    explorations: tuple[tuple[float, ExplorePicture], ...] = ()  # (from time, picture)
    world: World | None = None  # the twin's arena, when it is known
    world_problem: str = ""  # why a twin's run has no arena to draw ("" when it has)
    options: Options = field(default_factory=Options)
    options_problem: str = ""  # why the options are the defaults standing in
    programs: dict[str, tuple[str, str]] = field(default_factory=dict)  # level: (file, text)
    first_goal: Goal | None = None  # the goal the run was made with
    goals_logged: bool = False  # the log has a goal per tick (goal_x, ...)
    program_changes: tuple[tuple[float, str, str, str], ...] = ()  # applied while it ran

    @classmethod
    def load(cls, path: str | Path) -> Recording:
        path = Path(path)
        if not path.is_file():
            raise ReplayError(f"{path}: no such run log")
        meta = _read_sidecar(path.with_suffix(".json"))
        settings = meta.get("settings") or {}
        world, world_problem = _recorded_world(path, settings)
        options, options_problem = _recorded_options(path, settings)
        records, columns = _read_records(path)
        return cls(path, records, settings, meta.get("result"),
                   _read_sector_log(sectors_path(path)), world, world_problem,
                   options, options_problem, _recorded_programs(path, settings),
                   _recorded_goal(path, settings, meta.get("result")), "goal_x" in columns,
                   _recorded_changes(path, settings))

    def goal_at(self, index: int) -> Goal | None:
        """The goal as it was at record `index`: the one logged with the tick, or, for a
        log from before goals were logged per tick, the goal the run was made with."""
        if not self.records or not self.goals_logged:
            return self.first_goal
        return self.records[max(0, min(index, len(self.records) - 1))].goal

    def program_at(self, level: str | None, time: float | None = None,
                   ) -> tuple[str, str] | None:
        """`level`'s (file, text) as it ran at `time`: the file the run read, or the text
        applied in the window since (None: the log keeps no text for the level)."""
        program = self.programs.get(level) if level is not None else None
        for after, changed, source, text in self.program_changes:
            if changed == level and (time is None or time > after):
                program = (source, text)
        return program

    def rule_text(self, level: str | None, fired: str | None,
                  time: float | None = None) -> str | None:
        """The line of rule `fired` in `level`'s program as it ran at `time` (None when
        the log keeps no text, or the label is not a numbered rule, e.g. a fuzzy rule)."""
        program = self.program_at(level, time)
        if program is None or fired is None or not fired.isdigit():
            return None
        text = program[1]
        syntax, _ = parse_rules(text)
        line = next((item.span.line for item in syntax.items
                     if isinstance(item, Rule) and item.number == int(fired)), None)
        return None if line is None else split_lines(text)[line - 1].strip()

    def exploration_at(self, index: int) -> ExplorePicture | None:
        """The exploration's sectors, phase and target as they were at record `index`
        (None before the first picture, or for a run that did not explore)."""
        if not self.explorations or not self.records:
            return None
        time = self.records[max(0, min(index, len(self.records) - 1))].time
        at = bisect.bisect_right(self._exploration_times, time + 1e-9) - 1
        return self.explorations[at][1] if at >= 0 else None

    @cached_property
    def _exploration_times(self) -> list[float]:
        return [t for t, _ in self.explorations]

    @cached_property
    def _times(self) -> list[float]:
        return [record.time for record in self.records]

    def index_at(self, time: float) -> int:
        """The last record at or before `time` (0 before the first): what a slider shows."""
        return max(0, bisect.bisect_right(self._times, time) - 1)

    @property
    def duration(self) -> float:
        """The run's clock at its last record (s; 0 for a log without rows)."""
        return self.records[-1].time if self.records else 0.0

    def _upto(self, index: int) -> tuple[TickRecord, ...]:
        return self.records[:max(0, min(index, len(self.records) - 1)) + 1]

    def path_until(self, index: int) -> list[tuple[float, float]]:
        """Odometry (x, y) mm of records 0..index (clamped, as a slider may overshoot)."""
        return [(r.pose.x, r.pose.y) for r in self._upto(index)]

    def true_path_until(self, index: int) -> list[tuple[float, float]]:
        """The twin's true (x, y) of records 0..index; [] on a robot."""
        return [(r.true_pose.x, r.true_pose.y) for r in self._upto(index)
                if r.true_pose is not None]

    @property
    def world_path(self) -> Path | None:
        """The run's world file if it is still on disk: as named when absolute, else
        beside the log, in the folder the run was started from, then here."""
        name = self.settings.get("world")
        if not isinstance(name, str) or name.startswith("<"):
            return None
        return _looked_for(self.path, self.settings, name)[0]


class MapReplay:
    """The map as it was at a record: a fresh map (the recorded settings) fed the recorded
    percepts, forward from where it last was. Going back restarts from the nearest
    checkpoint (a copy kept every `CHECKPOINT_EVERY` records), so the same index always
    gives the same map, whichever way the slider came."""

    CHECKPOINT_EVERY = 250

    def __init__(self, recording: Recording) -> None:
        self.recording = recording
        self.settings = self._settings(recording)
        self._sink: MapSink | None = None
        self._fed = 0  # records fed to _sink so far
        self._checkpoints: dict[int, MapSink] = {}
        records = recording.records
        result = recording.result or {}
        # A run that reached its goal ended on a tick whose percept the map never saw
        # (the session stops before the levels run); leave it out here too.
        self._mapped = len(records) - (
            1 if records and result.get("outcome") == Outcome.GOAL_REACHED.value else 0)
        if self.settings is not None:
            self._checkpoints[0] = self.settings.make_sink(self._world_extent())

    @staticmethod
    def _settings(recording: Recording) -> MapSettings | None:
        described = recording.settings.get("map")
        if described is None:
            return None
        try:
            return MapSettings(method=described["method"], storage=described["storage"],
                               cell=float(described["cell"]),
                               sensors=tuple(int(s) for s in described["sensors"]))
        except (KeyError, TypeError, ValueError) as exc:
            raise ReplayError(f"{recording.path.with_suffix('.json')}: the map settings "
                              f"{described!r} make no map: {exc}") from None

    def _world_extent(self) -> tuple[float, float] | None:
        """The arena's size, which a static map's extent came from during the run."""
        assert self.settings is not None
        world = self.recording.world
        if self.settings.storage != "static" or world is None:
            return None  # a robot's run used the default extent too
        return (world.width, world.height)

    @property
    def enabled(self) -> bool:
        """Whether the run built a map (and so the replay has one to show)."""
        return self.settings is not None

    def image_at(self, index: int) -> MapImage | None:
        """The map after the percepts of records 0..index; None when the run built none."""
        if self.settings is None:
            return None
        target = min(max(index, 0) + 1, self._mapped)  # records to have fed
        if self._sink is None or target < self._fed:
            start = max(k for k in self._checkpoints if k <= target)
            self._sink, self._fed = copy.deepcopy(self._checkpoints[start]), start
        records = self.recording.records
        while self._fed < target:
            self._sink.update(records[self._fed])  # a TickRecord has a percept's pose, distances
            self._fed += 1
            if self._fed % self.CHECKPOINT_EVERY == 0 and self._fed not in self._checkpoints:
                self._checkpoints[self._fed] = copy.deepcopy(self._sink)
        return self._sink.grid_map.probability_image()
