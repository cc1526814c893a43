"""The tables of the options file besides [names]: each key's kind, unit and range.

One `Setting` per key says what it allows, for the checks, the file's comments and the
docs alike; one frozen dataclass per table holds its values and checks them when made.
`exmor.session.options` reads and writes the whole file.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass
from typing import Any, ClassVar, Sequence

from exmor.body import Body
from exmor.khepera.profiles import DEFAULT_ROBOT, PROFILES, RobotProfile
from exmor.maps import METHODS
from exmor.problems import FileProblems
from exmor.toml_reader import WINDOWS_PATHS
from exmor.toml_text import show, toml_number

AUTO_PROFILE = "auto"
"""The calibration profile value that picks the shipped profile for the light the twin's
world is lit by (a real robot's room is not known: darkness there)."""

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
            return '"auto", "darkness", "daylight" or the path of a profile file'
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
            hint = suggest(value, self.choices)
            return (f"{show(value)} is not an allowed value"
                    + (f" (did you mean {show(hint)}?)" if hint is not None else "")
                    + f"; allowed: {self.allowed()}{unit}")
        if self.kind == "profile":
            if isinstance(value, str) and any(c in value for c in "\n\t\r\b\f"):
                # "calib\new.toml" in double quotes holds a line feed where \n was typed
                return (f"the path {show(value)} holds a control character, an escape such "
                        f"as \\n or \\t in double quotes: {WINDOWS_PATHS}")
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
        if not is_number(value) or (whole and not isinstance(value, int)):
            form = ("a named speed or a number" if self.kind == "speed"
                    else "a whole number" if whole else "a number")
            return f"expected {form} {self.allowed()}{unit}, got {show(value)}"
        assert self.low is not None
        inside = ((value > self.low if self.above_low else value >= self.low)
                  and (self.high is None or value <= self.high))
        if inside or (self.or_zero and value == 0):
            return None
        return f"{show(value)} is outside the allowed range {self.allowed()}{unit}"


class Section:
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
class MotorOptions(Section):
    speed_limit: int = 20
    forward_speed: str | float = "slow"

    TABLE = "motor"
    SETTINGS = (
        Setting("speed_limit", "int", "pulses per 10 ms",
                "fastest wheel speed sent; 1 unit = 8.33 mm/s", 1, 127),
        Setting("forward_speed", "speed", "mm/s", "the forward level's speed",
                0, MAX_FORWARD_SPEED_MM_S))


@dataclass(frozen=True)
class GoalOptions(Section):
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
                "stuck at an obstacle, follow its outline until the goal is open again, "
                "and near a goal beside a wall pass the avoid level (not while exploring)"))


@dataclass(frozen=True)
class RobotOptions(Section):
    model: str = DEFAULT_ROBOT
    wheel_base: float = 0.0
    body_radius: float = 0.0

    TABLE = "robot"
    SETTINGS = (
        Setting("model", "choice", "", "the robot driven (its protocol, units and body)",
                choices=tuple(PROFILES)),
        Setting("wheel_base", "float", "mm",
                "distance between the wheels, 0 = the model's (53 on a Khepera I)", 40, 70,
                or_zero=True),
        Setting("body_radius", "float", "mm",
                "half the body's width, 0 = the model's (27.5 on a Khepera I)", 25, 40,
                or_zero=True))

    @property
    def profile(self) -> RobotProfile:
        """The robot model's profile (protocol, units, body)."""
        return PROFILES[self.model]

    def body(self) -> Body:
        """The model's body, with the wheel base and radius set here where they are not 0."""
        body = self.profile.body
        changes = {k: getattr(self, k) for k in ("wheel_base", "body_radius") if getattr(self, k)}
        if "body_radius" in changes:
            changes["radius"] = changes.pop("body_radius")
        return dataclasses.replace(body, **changes) if changes else body


@dataclass(frozen=True)
class LinkOptions(Section):
    baud: int = 0
    timeout: float = 0.5
    retries: int = 2
    terminator: str = "LF"

    TABLE = "link"
    SETTINGS = (
        Setting("baud", "choice", "baud",
                "serial rate, 0 = the model's usual (a Khepera I: 9600, 19200 or 38400, set "
                "by jumpers; a Khepera II adds 57600 and 115200; an e-puck: 115200)",
                choices=(0, 9600, 19200, 38400, 57600, 115200)),
        Setting("timeout", "float", "s", "wait this long for a reply", 0.05, 10),
        Setting("retries", "int", "",
                "send a command again this often if its reply is wrong or late", 0, 10),
        Setting("terminator", "choice", "", "what ends a command sent to the robot",
                choices=("LF", "CR", "CRLF")))


@dataclass(frozen=True)
class LoopOptions(Section):
    period: float = 0.0
    ambient_every: int = 10
    watchdog: float = 1.0

    TABLE = "loop"
    SETTINGS = (
        Setting("period", "float", "s",
                "control tick, 0 = the robot's own (a Khepera: as fast as the link allows, "
                "an e-puck: 0.03)", 0.01, 5, or_zero=True),
        Setting("ambient_every", "int", "ticks",
                "read ambient light (O) every N ticks, 0 = never", 0, 1000),
        Setting("watchdog", "float", "s",
                "stop the robot when the loop sent no command for this long (wall time)",
                0.1, 60))


@dataclass(frozen=True)
class SensorOptions(Section):
    profile: str = AUTO_PROFILE

    TABLE = "sensors"
    SETTINGS = (Setting("profile", "profile", "",
                        "IR calibration: auto = the one shipped for the light of the twin's "
                        "world (darkness on a robot); a relative path starts at this file's "
                        "folder"),)


@dataclass(frozen=True)
class MapOptions(Section):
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
class ExploreOptions(Section):
    sector: float = 80.0
    time_limit: float = 1200.0
    time_per_sector: float = 8.0

    TABLE = "explore"
    SETTINGS = (
        Setting("sector", "float", "mm",
                "side of a virtual sector: smaller sectors, more to visit, a finer map",
                30, 500),
        Setting("time_limit", "float", "s",
                "the exploration gives up after this long (on the run's clock)", 10, 36000),
        Setting("time_per_sector", "float", "s",
                "once the outer wall is known, the limit is at least this much per sector "
                "inside it, so a large room gets the time it needs (0: time_limit alone)",
                1, 600, or_zero=True))


SECTIONS: dict[str, type[Section]] = {cls.TABLE: cls for cls in (
    MotorOptions, GoalOptions, RobotOptions, LinkOptions, LoopOptions, SensorOptions,
    MapOptions, ExploreOptions)}
"""The tables of the file besides [names], in the order the file is written."""


def suggest(value: Any, candidates: Sequence[Any]) -> Any:
    """The candidate `value` was probably meant to be, or None."""
    if isinstance(value, str):
        for c in candidates:
            if isinstance(c, str) and c.lower() == value.lower():
                return c
        words = [c for c in candidates if isinstance(c, str)]
        close = difflib.get_close_matches(value, words, n=1, cutoff=0.6)
        return close[0] if close else None
    if is_number(value) and all(is_number(c) for c in candidates):
        nearest = min(candidates, key=lambda c: abs(c - value))
        return nearest if abs(nearest - value) <= 0.1 * abs(nearest) else None
    return None


def is_number(value: Any) -> bool:
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))
