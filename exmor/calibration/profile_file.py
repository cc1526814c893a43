"""Calibration profile files: reading one (every problem at once, each with its
FILE:LINE:COL), writing one, and the profiles shipped in exmor/data/calibration/."""

from __future__ import annotations

import math
import os
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from exmor.atomic import write_text_atomically
from exmor.body import SENSOR_COUNT
from exmor.calibration.profile import (BUILTIN_LIGHTS, DEFAULT_ROBOT, MAX_RAW, RAW_CEILING,
                                       CalibrationError, CalibrationProfile, SensorTable,
                                       rise_problem)
from exmor.text_file import NotUtf8Error, read_text, unread_reason
from exmor.toml_problems import TomlProblems, decode
from exmor.toml_text import toml_key, toml_number

_TOP_KEYS = ("name", "light", "measured", "robot", "max_raw", "detection_threshold",
             "max_range", "distances", "sensor")
_SENSOR_KEYS = ("raw",)


def load_profile(path: str | os.PathLike[str]) -> CalibrationProfile:
    """Read a profile file; CalibrationError naming FILE:LINE:COL when it is wrong."""
    source = str(path)
    try:
        text = read_text(path)
    except OSError as exc:
        raise CalibrationError([f"{source}: cannot read the calibration profile "
                                f"({unread_reason(path, exc)})"]) from None
    except NotUtf8Error as exc:
        raise CalibrationError([exc.message(source)]) from None
    return parse_profile(text, source)


def save_profile(path: str | os.PathLike[str], profile: CalibrationProfile) -> None:
    """Write `profile` atomically (a temporary file, then a rename)."""
    write_text_atomically(path, profile.to_toml())


def parse_profile(text: str, source: str = "<profile>") -> CalibrationProfile:
    """A profile from TOML text; `source` names it in messages. All problems at once."""
    data = decode(text, source, CalibrationError)
    reader = _Reader(source, text)
    profile = reader.profile(data)
    if profile is None:
        reader.problems.raise_if_any(CalibrationError)
        raise CalibrationError([f"{source}: not a calibration profile"])
    return profile


def builtin_path(light: str, robot: str = DEFAULT_ROBOT) -> tuple[str, ...]:
    """Where, inside the package, the profile shipped for `light` on `robot` lives: the
    Khepera I's in exmor/data/calibration/, each other robot's in a folder of its name."""
    folder = ("data", "calibration") + (() if robot == DEFAULT_ROBOT else (robot,))
    return folder + (f"{light}.toml",)


@lru_cache(maxsize=None)
def builtin_profile(light: str, robot: str = DEFAULT_ROBOT) -> CalibrationProfile:
    """The profile shipped for `light` ("darkness" or "daylight") on the robot model
    `robot`, measured on its twin."""
    if light not in BUILTIN_LIGHTS:
        raise CalibrationError([f"no built-in calibration profile for light {light!r}; "
                                f"built-in: {', '.join(BUILTIN_LIGHTS)}"])
    parts = builtin_path(light, robot)
    resource = resources.files("exmor").joinpath(*parts)
    if not resource.is_file():
        raise CalibrationError([f"no built-in calibration profile for the robot {robot!r}"])
    return parse_profile(resource.read_text(encoding="utf-8"), "exmor/" + "/".join(parts))


class _Reader:
    """Checks a decoded profile key by key; every problem goes to `problems`."""

    def __init__(self, source: str, text: str) -> None:
        self.source = source
        self.problems = TomlProblems(source, text)

    def get(self, data: dict[str, Any], key: str, form: str, ok: Any, *,
            required: bool = True, path: str | None = None) -> Any:
        """data[key] when `ok(value)` holds; else report it (or its absence) and None."""
        path = path or key
        if key not in data:
            if required:
                self.problems.missing(path, form)
            return None
        value = data[key]
        if not ok(value):
            self.problems.expected(path, form, value)
            return None
        return value

    def profile(self, data: dict[str, Any]) -> CalibrationProfile | None:
        self.problems.unknown_keys(data, _TOP_KEYS, "", "at the top level")
        text = "a string"
        default_name = "profile" if self.source.startswith("<") else Path(self.source).stem
        name = self.get(data, "name", text, _is_string, required=False)
        light = self.get(data, "light", 'a non-empty string such as "darkness"',
                         lambda v: _is_string(v) and v.strip())
        measured = self.get(data, "measured", text, _is_string, required=False)
        robot = self.get(data, "robot", 'a robot model such as "khepera1" or "epuck"',
                         lambda v: _is_string(v) and v.strip(), required=False)
        top = self.get(data, "max_raw", f"a whole number from 1 to {RAW_CEILING} (the robot's "
                       "largest reading: 1023 on a Khepera, 4095 on an e-puck)",
                       lambda v: _is_whole(v) and 1 <= v <= RAW_CEILING, required=False)
        top = MAX_RAW if top is None else top
        threshold = self.get(data, "detection_threshold",
                             f"a whole number from 0 to {top} (readings at or below it "
                             "mean nothing seen)", lambda v: _is_whole(v) and 0 <= v <= top)
        distances = self.distances(data)
        if distances is None:
            form, ok = "a positive number (mm)", lambda v: _is_number(v) and v > 0
        else:
            form = (f"a number from {toml_number(distances[0])} to {toml_number(distances[-1])} "
                    "(mm, within the measured distances)")
            ok = lambda v: _is_number(v) and distances[0] <= v <= distances[-1]  # noqa: E731
        max_range = self.get(data, "max_range", form, ok, required=False)
        tables = self.sensor_tables(data, distances, top)
        if self.problems or tables is None or distances is None:
            return None
        return CalibrationProfile(name or default_name, light, tables, threshold,
                                  distances[-1] if max_range is None else max_range,
                                  measured or "", (robot or DEFAULT_ROBOT).strip(), top)

    def numbers(self, data: dict[str, Any], key: str, path: str, form: str, each: str,
                ok: Any) -> list[float] | None:
        """A list of numbers, each checked by `ok`; every bad one is reported."""
        value = self.get(data, key, form, lambda v: isinstance(v, list), path=path)
        if value is None:
            return None
        bad = [i for i, v in enumerate(value) if not (_is_number(v) and ok(v))]
        for i in bad:
            self.problems.expected(f"{path}[{i}]", each, value[i])
        return None if bad else value

    def distances(self, data: dict[str, Any]) -> tuple[float, ...] | None:
        form = "a list of at least 2 increasing distances (mm)"
        value = self.numbers(data, "distances", "distances", form, "a positive number (mm)",
                             lambda v: v > 0)
        if value is None:
            return None
        if len(value) < 2:
            self.problems.expected("distances", form, value)
            return None
        for i in range(1, len(value)):
            if value[i] <= value[i - 1]:
                self.problems.add("distances", f"expected increasing distances (mm), but "
                          f"{toml_number(value[i])} follows {toml_number(value[i - 1])}")
                return None
        return tuple(float(d) for d in value)

    def sensor_tables(self, data: dict[str, Any], distances: tuple[float, ...] | None,
                      top: int) -> tuple[SensorTable, ...] | None:
        sensors = self.get(data, "sensor", f"tables [sensor.0] .. [sensor.{SENSOR_COUNT - 1}]"
                           ", each with raw = [...]", lambda v: isinstance(v, dict))
        if sensors is None:
            return None
        for key in sensors:
            if key not in [str(i) for i in range(SENSOR_COUNT)]:
                self.problems.add(f"sensor.{toml_key(key)}", f"unknown sensor; expected sensors 0 to "
                          f"{SENSOR_COUNT - 1}", at_key=True)
        count = f"{len(distances)} values, one per distance" if distances else "values"
        tables = []
        for index in range(SENSOR_COUNT):
            key = f"sensor.{index}"
            table = self.get(sensors, str(index), f"a table [{key}] with raw = [{count}]",
                             lambda v: isinstance(v, dict), path=key)
            if table is None:
                continue
            self.problems.unknown_keys(table, _SENSOR_KEYS, key + ".", "in a sensor table")
            raw = self.numbers(table, "raw", key + ".raw", f"a list of {count}",
                               f"a number from 0 to {top}", lambda v: 0 <= v <= top)
            if raw is None or distances is None:
                continue
            if len(raw) != len(distances):
                self.problems.add(key + ".raw", f"expected {count}, got {len(raw)}")
            elif rise := rise_problem(distances, raw):
                self.problems.add(key + ".raw", rise)
            else:
                tables.append(SensorTable(distances, tuple(raw)))
        return tuple(tables) if len(tables) == SENSOR_COUNT else None


def _is_string(value: Any) -> bool:
    return isinstance(value, str)


def _is_whole(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))
