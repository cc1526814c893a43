"""A recorded run read back: its records, paths and map at any tick (`exmor replay`).

The run log (`runlog.py`) is the only thing a past run leaves, so replaying reads it
strictly (`replay_files.py`): a damaged field is reported as FILE:LINE:COL, as the rule files
report errors, rather than shown as a wrong picture. The map is not stored in the log; it is
rebuilt by feeding a fresh map the recorded percepts, the way the map level fed it during the
run.
An exploring run's sectors come from its sector log (`run.sectors.jsonl`), when there is one.
The arena, the options and the controller texts come from the sidecar, which carries
them (`runlog.carried_settings`; `replay_settings.py`); an older log only names its world
file, which is then looked for beside the log and in the folder the run was started from.
"""

from __future__ import annotations

import bisect
import copy
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

from exmor.behaviours.explore.picture import ExplorePicture
from exmor.behaviours.percept import Goal
from exmor.khepera.twin.world import World
from exmor.language.text import split_lines
from exmor.maps import MapImage, MapSink
from exmor.rules.parser import parse as parse_rules
from exmor.rules.syntax import Rule
from exmor.session.link import BUILTIN_BOX
from exmor.session.mapping import MapSettings
from exmor.session.options import Options
from exmor.session.records import Outcome, TickRecord
from exmor.session.replay_files import ReplayError, read_records, read_sector_log, read_sidecar
from exmor.session.replay_settings import (looked_for, recorded_changes, recorded_goal,
                                           recorded_options, recorded_programs, recorded_world)
from exmor.session.runlog import sectors_path

__all__ = ["BUILTIN_WORLD", "MapReplay", "Recording", "ReplayError"]

BUILTIN_WORLD = BUILTIN_BOX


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
        meta = read_sidecar(path.with_suffix(".json"))
        settings = meta.get("settings") or {}
        world, world_problem = recorded_world(path, settings)
        options, options_problem = recorded_options(path, settings)
        records, columns = read_records(path)
        return cls(path, records, settings, meta.get("result"),
                   read_sector_log(sectors_path(path)), world, world_problem,
                   options, options_problem, recorded_programs(path, settings),
                   recorded_goal(path, settings, meta.get("result")), "goal_x" in columns,
                   recorded_changes(path, settings))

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
        return looked_for(self.path, self.settings, name)[0]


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
