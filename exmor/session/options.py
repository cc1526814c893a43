"""The options file: what a student or teacher sets once, in one TOML file.

The paper's option dialogs change the named values (`close` = 50 mm) and the settings
of each part. Here they live in one file a person can read and mail: `[names.*]` tables
(read by `exmor.rules.names_file`) and one table per part below. Every key may be left
out; a wrong or unknown key is refused with FILE:LINE:COL and the allowed range, all
problems at once. The format is documented in docs/options.md.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, ClassVar, Mapping, Sequence

from exmor.atomic import write_text_atomically
from exmor.calibration import BUILTIN_LIGHTS, CalibrationProfile, builtin_profile, load_profile
from exmor.maps import METHODS
from exmor.problems import FileProblems
from exmor.rules.limits import OutputLimits
from exmor.rules.names import DEFAULT_NAMES, NamedValues
from exmor.rules.names_file import NamesFileError, dump_names, parse_names
from exmor.toml_positions import locate
from exmor.toml_reader import TomlError, read_toml
from exmor.toml_text import show, toml_key, toml_number

MAX_FORWARD_SPEED_MM_S = 1000.0
"""About 120 speed units: the Khepera's top speed is 127 units, about 1 m/s."""


class OptionsError(FileProblems):
    """Options that cannot be used; `problems` holds every message at once."""


@dataclass(frozen=True)
class Setting:
    """One key of a table: its kind, unit and allowed values, for checks, files and docs."""

    key: str
    kind: str  # "int", "float", "choice", "speed" (a named v value or mm/s), "profile",
    # "sensors" (a list of distinct sensor numbers 0..7), "bool" (true or false)
    unit: str
    help: str  # what it is, for file comments
    low: float | None = None
    high: float | None = None
    above_low: bool = False  # the low end itself is not allowed
    or_zero: bool = False  # 0 is allowed besides low..high
    choices: tuple[Any, ...] = ()

    def allowed(self) -> str:
        """The allowed values in words, as messages and file comments give them."""
        if self.kind == "choice":
            return ", ".join(show(c) for c in self.choices)
        if self.kind == "profile":
            return '"darkness", "daylight" or the path of a profile file'
        if self.kind == "sensors":
            return "a list of distinct sensor numbers 0..7, at least one"
        if self.kind == "bool":
            return "true or false"
        if self.above_low:
            span = f"more than {toml_number(self.low)}"
            return span + (f", at most {toml_number(self.high)}" if self.high is not None else "")
        span = f"{toml_number(self.low)}..{toml_number(self.high)}"
        return f"0, or {span}" if self.or_zero else span

    def described(self) -> str:
        """`allowed`, with the names a speed may also be, for file comments and docs."""
        if self.kind == "speed":
            return f"a name from [names.v], or {self.allowed()}"
        return self.allowed()

    def problem(self, value: Any) -> str | None:
        """Why `value` cannot be this setting, or None when it can."""
        unit = f" ({self.unit})" if self.unit else ""
        if self.kind == "choice":
            if value in self.choices and type(value) is type(self.choices[0]):
                return None
            hint = _suggest(value, self.choices)
            return (f"{show(value)} is not an allowed value"
                    + (f" (did you mean {show(hint)}?)" if hint is not None else "")
                    + f"; allowed: {self.allowed()}{unit}")
        if self.kind == "profile":
            if isinstance(value, str) and value.strip() and "\0" not in value:
                return None
            return f"expected {self.allowed()}, got {show(value)}"
        if self.kind == "sensors":
            ok = (isinstance(value, (list, tuple)) and value
                  and all(isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= 7
                          for v in value)
                  and len(set(value)) == len(value))
            return None if ok else f"expected {self.allowed()}, got {show(value)}"
        if self.kind == "bool":
            return None if isinstance(value, bool) else \
                f"expected true or false, got {show(value)}"
        if self.kind == "speed" and isinstance(value, str):
            return None if value else "expected a named speed or a number (mm/s), got \"\""
        whole = self.kind == "int"
        if not _is_number(value) or (whole and not isinstance(value, int)):
            form = ("a named speed or a number" if self.kind == "speed"
                    else "a whole number" if whole else "a number")
            return f"expected {form} {self.allowed()}{unit}, got {show(value)}"
        assert self.low is not None
        inside = ((value > self.low if self.above_low else value >= self.low)
                  and (self.high is None or value <= self.high))
        if inside or (self.or_zero and value == 0):
            return None
        return f"{show(value)} is outside the allowed range {self.allowed()}{unit}"


class _Section:
    """A table of the file: frozen, checked when made, `replace` returns a checked copy."""

    TABLE: ClassVar[str]
    SETTINGS: ClassVar[tuple[Setting, ...]]

    def __post_init__(self) -> None:
        problems = []
        for setting in self.SETTINGS:
            value = getattr(self, setting.key)
            reason = setting.problem(value)
            if reason:
                problems.append(f"{self.TABLE}.{setting.key}: {reason}")
            elif setting.kind in ("float", "speed") and not isinstance(value, str):
                object.__setattr__(self, setting.key, float(value))
            elif setting.kind == "sensors":
                object.__setattr__(self, setting.key, tuple(value))
        if problems:
            raise OptionsError(problems)

    def replace(self, **changes: Any) -> Any:
        return dataclasses.replace(self, **changes)  # type: ignore[type-var]


@dataclass(frozen=True)
class MotorOptions(_Section):
    speed_limit: int = 20
    forward_speed: str | float = "slow"

    TABLE = "motor"
    SETTINGS = (
        Setting("speed_limit", "int", "pulses per 10 ms",
                "fastest wheel speed sent; 1 unit = 8.33 mm/s", 1, 127),
        Setting("forward_speed", "speed", "mm/s", "the forward level's speed",
                0, MAX_FORWARD_SPEED_MM_S))


@dataclass(frozen=True)
class GoalOptions(_Section):
    distance_tolerance: float = 10.0
    heading_tolerance: float = 5.0
    escape: bool = True

    TABLE = "goal"
    SETTINGS = (
        Setting("distance_tolerance", "float", "mm", "the goal is reached this near",
                0, None, above_low=True),
        Setting("heading_tolerance", "float", "degrees",
                "and facing its heading within this angle", 0, 180, above_low=True),
        Setting("escape", "bool", "",
                "stuck at an obstacle, follow its outline until the goal is open again "
                "(not while exploring)"))


@dataclass(frozen=True)
class RobotOptions(_Section):
    wheel_base: float = 53.0
    body_radius: float = 27.5

    TABLE = "robot"
    SETTINGS = (
        Setting("wheel_base", "float", "mm", "distance between the wheels; 52 on some robots",
                40, 70),
        Setting("body_radius", "float", "mm",
                "half the body's width; the sensors sit 25 mm from the centre", 25, 40))


@dataclass(frozen=True)
class LinkOptions(_Section):
    baud: int = 9600
    timeout: float = 0.5
    retries: int = 2
    terminator: str = "LF"

    TABLE = "link"
    SETTINGS = (
        Setting("baud", "choice", "baud",
                "serial rate (a Khepera I: 9600, 19200 or 38400, set by jumpers)",
                choices=(9600, 19200, 38400, 57600, 115200)),
        Setting("timeout", "float", "s", "wait this long for a reply", 0.05, 10),
        Setting("retries", "int", "",
                "send a command again this often if its reply is wrong or late", 0, 10),
        Setting("terminator", "choice", "", "what ends a command sent to the robot",
                choices=("LF", "CR", "CRLF")))


@dataclass(frozen=True)
class LoopOptions(_Section):
    period: float = 0.0
    ambient_every: int = 10
    watchdog: float = 1.0

    TABLE = "loop"
    SETTINGS = (
        Setting("period", "float", "s", "control tick, 0 = as fast as the link allows",
                0.01, 5, or_zero=True),
        Setting("ambient_every", "int", "ticks",
                "read ambient light (O) every N ticks, 0 = never", 0, 1000),
        Setting("watchdog", "float", "s",
                "stop the robot when the loop sent no command for this long (wall time)",
                0.1, 60))


@dataclass(frozen=True)
class SensorOptions(_Section):
    profile: str = "darkness"

    TABLE = "sensors"
    SETTINGS = (Setting("profile", "profile", "",
                        "IR calibration (a relative path starts at this file's folder)"),)


@dataclass(frozen=True)
class MapOptions(_Section):
    method: str = "elfes"
    storage: str = "dynamic"
    cell: float = 5.0
    sensors: tuple[int, ...] = (0, 1, 2, 3, 4, 5)

    TABLE = "map"
    SETTINGS = (
        Setting("method", "choice", "", "how a grid map is built, when one is built",
                choices=METHODS),
        Setting("storage", "choice", "",
                "dynamic: grows in tiles as the robot goes; static: one fixed array",
                choices=("dynamic", "static")),
        Setting("cell", "float", "mm", "side of a grid cell", 0.5, 100),
        Setting("sensors", "sensors", "",
                "the IR sensors that feed the map (0 left 90° ... 5 right 90°, 6 and 7 "
                "behind)"))


@dataclass(frozen=True)
class ExploreOptions(_Section):
    sector: float = 80.0
    time_limit: float = 1200.0

    TABLE = "explore"
    SETTINGS = (
        Setting("sector", "float", "mm",
                "side of a virtual sector: smaller sectors, more to visit, a finer map",
                30, 500),
        Setting("time_limit", "float", "s",
                "the exploration gives up after this long (on the run's clock)", 10, 36000))


SECTIONS: dict[str, type[_Section]] = {cls.TABLE: cls for cls in (
    MotorOptions, GoalOptions, RobotOptions, LinkOptions, LoopOptions, SensorOptions,
    MapOptions, ExploreOptions)}
"""The tables of the file besides [names], in the order the file is written."""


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

    def replace(self, **changes: Any) -> Options:
        """A checked copy with some parts replaced: `o.replace(motor=o.motor.replace(...))`."""
        return dataclasses.replace(self, **changes)

    def output_limits(self) -> OutputLimits:
        """What the wheels drive with these options, for the checker's beyond-limit
        warnings (the window checks with the options it runs, not the defaults)."""
        return OutputLimits(self.motor.speed_limit, self.robot.wheel_base)

    def forward_speed_mm_s(self) -> float:
        """The forward speed in mm/s, looking a name up in the named speeds."""
        speed = self.motor.forward_speed
        return self.names.value("v", speed) if isinstance(speed, str) else float(speed)


def forward_speed_problem(speed: str | float, names: NamedValues) -> str | None:
    """Why a named forward speed cannot be used with `names` (None when it can)."""
    if not isinstance(speed, str):
        return None
    value = names.get("v", speed)
    known = names.names("v")
    if value is None:
        hint = _suggest(speed, known)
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
    env = os.environ if environ is None else environ
    on_windows = os.name == "nt" if windows is None else windows
    if on_windows:
        base = env.get("APPDATA") or str(Path.home() / "AppData" / "Roaming")
        return Path(base) / "exmor" / "options.toml"
    xdg = env.get("XDG_CONFIG_HOME", "")
    base_path = Path(xdg) if xdg and os.path.isabs(xdg) else Path.home() / ".config"
    return base_path / "exmor" / "options.toml"


def load_options(path: str | os.PathLike[str], *, missing_ok: bool = False) -> Options:
    """Read an options file; `missing_ok` gives the defaults when there is none."""
    source = str(path)
    try:
        text = Path(path).read_bytes().decode("utf-8-sig")
    except OSError as exc:
        if missing_ok and isinstance(exc, FileNotFoundError):
            return Options()
        raise OptionsError([f"{source}: cannot read the options file "
                            f"({exc.strerror or exc})"]) from None
    except UnicodeDecodeError as exc:
        raise OptionsError([f"{source}: the file is not UTF-8 text (byte {exc.start})"]) from None
    return parse_options(text, source)


def parse_options(text: str, source: str = "<options>") -> Options:
    """Options from the text of an options file; OptionsError lists every problem."""
    try:
        data = read_toml(text)
    except TomlError as exc:
        raise OptionsError([exc.message(source)]) from None
    problems: list[tuple[int, int, str]] = []

    def fail(path: str, message: str, *, at_key: bool = False) -> None:
        where = locate(text, path, at_key=at_key)
        line, column = where or (0, 0)
        place = f"{source}:{line}:{column}" if where else source
        problems.append((line, column, f"{place}: {path}: {message}"))

    sections: dict[str, dict[str, Any]] = {}
    for table, value in data.items():
        if table == "names":
            continue
        if table not in SECTIONS:
            fail(toml_key(table), _unknown_top(table, value), at_key=True)
        elif not isinstance(value, dict):
            fail(table, f"expected a table [{table}], got {show(value)}")
        else:
            sections[table] = _read_section(SECTIONS[table], value, fail)
    names: NamedValues | None = None
    try:
        names = parse_names(text, source)
    except NamesFileError as exc:
        for d in exc.diagnostics:
            place = f"{d.file}:{d.line}:{d.col}" if d.line > 0 else d.file
            hint = f" ({d.hint})" if d.hint else ""
            problems.append((d.line, d.col, f"{place}: {d.message}{hint}"))
    speed = sections.get("motor", {}).get("forward_speed")
    if speed is not None and names is not None:
        reason = forward_speed_problem(speed, names)
        if reason:
            fail("motor.forward_speed", reason)
    if problems:
        raise OptionsError([message for *_, message in sorted(problems)])
    assert names is not None
    parts = {table: cls(**sections.get(table, {})) for table, cls in SECTIONS.items()}
    return Options(names=names, **parts)  # type: ignore[arg-type]


def _read_section(cls: type[_Section], table: dict[str, Any],
                  fail: Callable[..., None]) -> dict[str, Any]:
    """The good values of one table; each bad or unknown key is reported through `fail`."""
    settings = {s.key: s for s in cls.SETTINGS}
    good = {}
    for key, value in table.items():
        path = f"{cls.TABLE}.{toml_key(key)}"
        setting = settings.get(key)
        if setting is None:
            fail(path, _unknown_key(cls, key), at_key=True)
            continue
        reason = setting.problem(value)
        if reason:
            fail(path, reason)
        else:
            good[key] = value
    return good


def _unknown_top(name: str, value: Any) -> str:
    tables = ", ".join(["names", *SECTIONS])
    if isinstance(value, dict):
        hint = _suggest(name, ["names", *SECTIONS])
        return ("unknown table" + (f" (did you mean {hint}?)" if hint else "")
                + f"; the tables are {tables}")
    owners = [f"{t}.{name}" for t, cls in SECTIONS.items()
              if name in {s.key for s in cls.SETTINGS}]
    hint = owners[0] if owners else _suggest(name, _all_paths())
    return ("unknown key at the top level" + (f" (did you mean {hint}?)" if hint else "")
            + f"; keys belong in the tables {tables}")


def _unknown_key(cls: type[_Section], key: str) -> str:
    keys = [s.key for s in cls.SETTINGS]
    hint = _suggest(key, keys)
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


def resolve_profile(options: Options, options_path: str | os.PathLike[str] | None = None
                    ) -> CalibrationProfile:
    """The calibration profile options name: built in, or a file (relative to the options).

    A bad or missing profile file raises CalibrationError (a ValueError) naming it.
    """
    value = options.sensors.profile
    if value in BUILTIN_LIGHTS:
        return builtin_profile(value)
    path = Path(value).expanduser()
    if not path.is_absolute() and options_path is not None:
        path = Path(options_path).parent / path
    return load_profile(path)


def _suggest(value: Any, candidates: Sequence[Any]) -> Any:
    """The candidate `value` was probably meant to be, or None."""
    if isinstance(value, str):
        for c in candidates:
            if isinstance(c, str) and c.lower() == value.lower():
                return c
        words = [c for c in candidates if isinstance(c, str)]
        close = difflib.get_close_matches(value, words, n=1, cutoff=0.6)
        return close[0] if close else None
    if _is_number(value) and all(_is_number(c) for c in candidates):
        nearest = min(candidates, key=lambda c: abs(c - value))
        return nearest if abs(nearest - value) <= 0.1 * abs(nearest) else None
    return None


def _is_number(value: Any) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))
