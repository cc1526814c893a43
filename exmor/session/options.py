"""The options file: what a student or teacher sets once, in one TOML file.

The paper's option dialogs change the named values (`close` = 50 mm) and the settings
of each part. Here they live in one file a person can read and mail: `[names.*]` tables
(read by `exmor.language.names_file`) and one table per part (`option_tables`). Every key
may be left out; a wrong or unknown key is refused with FILE:LINE:COL and the allowed
range, all problems at once. The format is documented in docs/options.md.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from exmor.atomic import write_text_atomically
from exmor.calibration import (BUILTIN_LIGHTS, CalibrationError, CalibrationProfile,
                              builtin_profile, load_profile)
from exmor.language.limits import OutputLimits
from exmor.language.names import DEFAULT_NAMES, NamedValues
from exmor.language.names_file import NamesFileError, dump_names, parse_names
from exmor.session.option_tables import (AUTO_PROFILE, MAX_FORWARD_SPEED_MM_S, SECTIONS,
                                         ExploreOptions, GoalOptions, LinkOptions,
                                         LoopOptions, MapOptions, MotorOptions, OptionsError,
                                         RobotOptions, SensorOptions, Setting, Section,
                                         suggest)
from exmor.session.user_dirs import exmor_dir
from exmor.text_file import NotUtf8Error, read_text, unread_reason
from exmor.toml_problems import TomlProblems, decode
from exmor.khepera.profiles import DEFAULT_ROBOT, PROFILES
from exmor.toml_text import show, toml_key, toml_number
from exmor.units import KHEPERA_I_UNITS

__all__ = ["AUTO_PROFILE", "MAX_FORWARD_SPEED_MM_S", "SECTIONS", "ExploreOptions",
           "GoalOptions", "LinkOptions", "LoopOptions", "MapOptions", "MotorOptions",
           "Options", "OptionsError", "RobotOptions", "SensorOptions", "Setting",
           "baud_problem", "default_options_path", "dump_options", "forward_speed_problem",
           "load_options", "parse_options", "resolve_profile", "save_options"]


@dataclass(frozen=True)
class Options:
    """Everything the options file holds; frozen, checked when made."""

    names: NamedValues = DEFAULT_NAMES
    motor: MotorOptions = field(default_factory=MotorOptions)
    goal: GoalOptions = field(default_factory=GoalOptions)
    robot: RobotOptions = field(default_factory=RobotOptions)
    link: LinkOptions = field(default_factory=LinkOptions)
    loop: LoopOptions = field(default_factory=LoopOptions)
    sensors: SensorOptions = field(default_factory=SensorOptions)
    map: MapOptions = field(default_factory=MapOptions)
    explore: ExploreOptions = field(default_factory=ExploreOptions)

    def __post_init__(self) -> None:
        if not isinstance(self.names, NamedValues):
            raise OptionsError([f"names: expected NamedValues, got {type(self.names).__name__}"])
        for table, cls in SECTIONS.items():
            if not isinstance(getattr(self, table), cls):
                raise OptionsError([f"{table}: expected {cls.__name__}"])
        reason = forward_speed_problem(self.motor.forward_speed, self.names)
        if reason:
            raise OptionsError([f"motor.forward_speed: {reason}"])
        reason = baud_problem(self.link.baud, self.robot.model)
        if reason:
            raise OptionsError([f"link.baud: {reason}"])

    def baud(self) -> int:
        """The serial rate: link.baud, or the robot model's usual one when it is 0."""
        return self.link.baud or self.robot.profile.default_baud

    def replace(self, **changes: Any) -> Options:
        """A checked copy with some parts replaced: `o.replace(motor=o.motor.replace(...))`."""
        return dataclasses.replace(self, **changes)

    def output_limits(self) -> OutputLimits:
        """What the wheels drive with these options, for the checker's beyond-limit
        warnings (the window checks with the options it runs, not the defaults)."""
        model = self.robot.profile
        limit = self.wheel_limit()
        note = "" if model.units == KHEPERA_I_UNITS else (
            f"motor.speed_limit is {self.motor.speed_limit} Khepera I units in the options, "
            f"{limit} of {model.title}'s speed units")
        return OutputLimits(limit, self.robot.body().wheel_base, model.units, note,
                            max(model.proximity_max, model.ambient_max))

    def wheel_limit(self) -> int:
        """motor.speed_limit in the robot's own speed units.

        The option counts Khepera I units (8.33 mm/s each); another robot gets the same
        speed in mm/s in its units, rounded down, at most its top speed.
        """
        wheel_units = self.robot.profile.units
        if wheel_units == KHEPERA_I_UNITS:
            return self.motor.speed_limit
        mm_s = KHEPERA_I_UNITS.speed_units_to_mm_s(self.motor.speed_limit)
        own = math.floor(wheel_units.mm_s_to_speed_units(mm_s) + 1e-9)
        return max(1, min(wheel_units.max_speed_units, own))

    def forward_speed_mm_s(self) -> float:
        """The forward speed in mm/s, looking a name up in the named speeds."""
        speed = self.motor.forward_speed
        return self.names.value("v", speed) if isinstance(speed, str) else float(speed)


def baud_problem(baud: int, model: str) -> str | None:
    """Why the serial rate `baud` cannot reach the robot model `model` (None when it can)."""
    robot = PROFILES.get(model)
    if not baud or robot is None or baud in robot.baud_rates:
        return None
    return (f"{baud} is not a rate {robot.title} speaks; allowed: "
            f"{', '.join(map(str, robot.baud_rates))}, or 0 for its usual {robot.default_baud}")


def forward_speed_problem(speed: str | float, names: NamedValues) -> str | None:
    """Why a named forward speed cannot be used with `names` (None when it can)."""
    if not isinstance(speed, str):
        return None
    value = names.get("v", speed)
    known = names.names("v")
    if value is None:
        hint = suggest(speed, known)
        number = speed.strip().lstrip("+-").replace(".", "", 1).isdigit()
        return (f"{show(speed)} is not a named speed"
                + (f" (did you mean {show(hint)}?)" if hint else "")
                + ("; write numbers without quotes" if number else
                   f"; the named speeds are {', '.join(known)}, or give a number in mm/s"))
    if not 0 <= value <= MAX_FORWARD_SPEED_MM_S:
        return (f"{show(speed)} means {toml_number(value)} mm/s, outside the allowed range "
                f"0..{toml_number(MAX_FORWARD_SPEED_MM_S)} (mm/s)")
    return None


def default_options_path(*, environ: Mapping[str, str] | None = None,
                         windows: bool | None = None) -> Path:
    """$XDG_CONFIG_HOME/exmor/options.toml, else ~/.config/...; %APPDATA%\\exmor on Windows."""
    return exmor_dir("APPDATA", ("AppData", "Roaming"), "XDG_CONFIG_HOME", (".config",),
                     environ=environ, windows=windows) / "options.toml"


def load_options(path: str | os.PathLike[str], *, missing_ok: bool = False) -> Options:
    """Read an options file; `missing_ok` gives the defaults when there is none."""
    source = str(path)
    try:
        text = read_text(path)
    except OSError as exc:
        if missing_ok and isinstance(exc, FileNotFoundError):
            return Options()
        raise OptionsError([f"{source}: cannot read the options file "
                            f"({unread_reason(path, exc)})"]) from None
    except NotUtf8Error as exc:
        raise OptionsError([exc.message(source)]) from None
    return parse_options(text, source)


def parse_options(text: str, source: str = "<options>") -> Options:
    """Options from the text of an options file; OptionsError lists every problem."""
    data = decode(text, source, OptionsError)
    problems = TomlProblems(source, text)
    sections: dict[str, dict[str, Any]] = {}
    for table, value in data.items():
        if table == "names":
            continue
        if table not in SECTIONS:
            problems.add(toml_key(table), _unknown_top(table, value), at_key=True)
        elif not isinstance(value, dict):
            problems.add(table, f"expected a table [{table}], got {show(value)}")
        else:
            sections[table] = _read_section(SECTIONS[table], value, problems)
    names: NamedValues | None = None
    try:
        names = parse_names(text, source)
    except NamesFileError as exc:
        for d in exc.diagnostics:
            place = f"{d.file}:{d.line}:{d.col}" if d.line > 0 else d.file
            hint = f" ({d.hint})" if d.hint else ""
            problems.add_at((d.line, d.col), f"{place}: {d.message}{hint}")
    speed = sections.get("motor", {}).get("forward_speed")
    if speed is not None and names is not None:
        reason = forward_speed_problem(speed, names)
        if reason:
            problems.add("motor.forward_speed", reason)
    baud = sections.get("link", {}).get("baud")
    if baud is not None:
        reason = baud_problem(baud, sections.get("robot", {}).get("model", DEFAULT_ROBOT))
        if reason:
            problems.add("link.baud", reason)
    problems.raise_if_any(OptionsError)
    assert names is not None
    parts = {table: cls(**sections.get(table, {})) for table, cls in SECTIONS.items()}
    return Options(names=names, **parts)  # type: ignore[arg-type]


def _read_section(cls: type[Section], table: dict[str, Any],
                  problems: TomlProblems) -> dict[str, Any]:
    """The good values of one table; each bad or unknown key is told to `problems`."""
    settings = {s.key: s for s in cls.SETTINGS}
    good = {}
    for key, value in table.items():
        path = f"{cls.TABLE}.{toml_key(key)}"
        setting = settings.get(key)
        if setting is None:
            problems.add(path, _unknown_key(cls, key), at_key=True)
            continue
        reason = setting.problem(value)
        if reason:
            problems.add(path, reason)
        else:
            good[key] = value
    return good


def _unknown_top(name: str, value: Any) -> str:
    tables = ", ".join(["names", *SECTIONS])
    if isinstance(value, dict):
        hint = suggest(name, ["names", *SECTIONS])
        return ("unknown table" + (f" (did you mean {hint}?)" if hint else "")
                + f"; the tables are {tables}")
    owners = [f"{t}.{name}" for t, cls in SECTIONS.items()
              if name in {s.key for s in cls.SETTINGS}]
    hint = owners[0] if owners else suggest(name, _all_paths())
    return ("unknown key at the top level" + (f" (did you mean {hint}?)" if hint else "")
            + f"; keys belong in the tables {tables}")


def _unknown_key(cls: type[Section], key: str) -> str:
    keys = [s.key for s in cls.SETTINGS]
    hint = suggest(key, keys)
    if hint is None:
        owners = [p for p in _all_paths() if p.endswith("." + key)]
        hint = owners[0] if owners else None
    return ("unknown key" + (f" (did you mean {hint}?)" if hint else "")
            + f"; the keys of [{cls.TABLE}] are {', '.join(keys)}")


def _all_paths() -> list[str]:
    return [f"{t}.{s.key}" for t, cls in SECTIONS.items() for s in cls.SETTINGS]


def dump_options(options: Options) -> str:
    """The whole file, every key written, commented with units, ranges and defaults.

    `parse_options(dump_options(o)) == o` whenever o's names keep every default name (the
    names format can add and change names, not remove them).
    """
    out = ["# ExmoR options (docs/options.md). Every key may be left out: it then keeps",
           "# its default.", ""]
    for table, cls in SECTIONS.items():
        section = getattr(options, table)
        out.append(f"[{table}]")
        defaults = cls()
        for setting in cls.SETTINGS:
            value = getattr(section, setting.key)
            unit = f" ({setting.unit})" if setting.unit else ""
            out.append(f"# {setting.help}")
            out.append(f"# allowed: {setting.described()}{unit}; default "
                       f"{show(getattr(defaults, setting.key))}")
            out.append(f"{setting.key} = {show(value, limit=None)}")
        out.append("")
    return "\n".join(out) + "\n" + dump_names(options.names)


def save_options(path: str | os.PathLike[str], options: Options) -> None:
    """Write the whole file atomically, creating its folder; the old file stays on failure."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    write_text_atomically(path, dump_options(options))


def resolve_profile(options: Options, options_path: str | os.PathLike[str] | None = None,
                    light: str | None = None) -> CalibrationProfile:
    """The calibration profile options name: built in (the one shipped for the options'
    robot), or a file (relative to the options), which must have been measured on that
    robot model. `auto` is the built-in one of `light`, the light of the twin's world
    (None: a real robot, whose room's light is not known; darkness then).

    A bad or missing profile file, or one of another robot, raises CalibrationError (a
    ValueError) naming it.
    """
    value = options.sensors.profile
    model = options.robot.profile
    if value == AUTO_PROFILE:
        return builtin_profile(light if light in BUILTIN_LIGHTS else "darkness", model.name)
    if value in BUILTIN_LIGHTS:
        return builtin_profile(value, model.name)
    path = Path(value).expanduser()
    if not path.is_absolute() and options_path is not None:
        path = Path(options_path).parent / path
    profile = load_profile(path)
    if profile.robot != model.name:
        raise CalibrationError([
            f"{path}: this calibration was measured on the robot {show(profile.robot)}, but "
            f"the run drives {show(model.name)} ({model.title}); measure one on it "
            f"(exmor calibrate --robot {model.name}), or, if it truly is that robot's, "
            f"write robot = {show(model.name)} in the file"])
    return profile
