"""Reading a world file: every problem at once, each naming file, line, column and key.

Users keep worlds as small TOML files and mail them to each other, so a bad file must say
exactly where it is wrong (file, key, expected form) and a typo must not pass silently.
A file with several mistakes gets them all in one message, in the order of the file.
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path
from typing import Any, Mapping

from exmor.body import KHEPERA_I
from exmor.geometry import polygon_area, polygon_is_simple
from exmor.khepera.twin.world import (DEFAULT_START, DEFAULT_WALL_THICKNESS, LIGHT_CONDITIONS,
                                      MAX_ARENA_MM, MAX_COORDINATE_MM, MAX_CORNERS,
                                      MAX_OBSTACLES, MAX_POLYGON_POINTS, MAX_WORLD_BYTES,
                                      SHAPE_KEYS, SURFACE_REFLECTANCE, Obstacle, Params, World)
from exmor.problems import FileProblems
from exmor.text_file import NotUtf8Error, read_text, unread_reason
from exmor.toml_problems import TomlProblems, decode
from exmor.toml_text import show, toml_number

_TOP_KEYS = ("name", "width", "height", "light", "start", "obstacle")
_START_KEYS = ("x", "y", "heading")
_SHAPES = 'one of "box", "circle", "polygon", "wall"'
_SHAPE_WORDS = {"rectangle": "box", "rect": "box", "square": "box", "cube": "box",
                "block": "box", "round": "circle", "disc": "circle", "disk": "circle",
                "cylinder": "circle", "pillar": "circle", "triangle": "polygon",
                "line": "wall", "segment": "wall"}
"""Other words a teacher may write for a shape, for "did you mean"."""
_KEY_WORDS = {"width": "w", "height": "h", "radius": "r", "start": "from", "end": "to",
              "corners": "points", "vertices": "points", "colour": "surface",
              "color": "surface", "reflectance": "surface"}
"""Other words for an obstacle's keys, for "did you mean"."""
_MM = "a number (mm)"
_POSITIVE_MM = "a positive number (mm)"
_POINT = "[x, y] (mm)"
_SURFACE_FORM = '"white", "black" or a number from 0 to 1'


class WorldError(FileProblems):
    """A world file that cannot be used; each message names the file and the key."""


def load_world(path: str | Path, *, body_radius: float = KHEPERA_I.radius) -> World:
    """Read a world file; raise WorldError naming the file and key when it is wrong."""
    source = str(path)
    try:
        size = Path(path).stat().st_size
        if size > MAX_WORLD_BYTES:
            raise WorldError([_too_large(source, size)])
        text = read_text(path)
    except OSError as exc:
        raise WorldError([f"{source}: cannot read: {unread_reason(path, exc)}"]) from None
    except NotUtf8Error as exc:
        raise WorldError([exc.message(source)]) from None
    return parse_world(text, source, body_radius=body_radius)


def parse_world(text: str, source: str = "<string>", *,
                body_radius: float = KHEPERA_I.radius) -> World:
    """Build a World from TOML text; `source` names it in error messages.

    A World never changes once built, so the same text is read once per process: a
    class's trials in `exmor compare` (thousands, in a few worker processes) share the
    worker's World, and with it the packed geometry and its parts (`Scene.near`)."""
    if len(text) > MAX_WORLD_BYTES:
        raise WorldError([_too_large(source, len(text.encode("utf-8")))])
    return _parsed(text, source, float(body_radius))


@lru_cache(maxsize=4)
def _parsed(text: str, source: str, body_radius: float) -> World:
    data = decode(text, source, WorldError)
    return _Reader(source, text).world(data, body_radius)


class _Reader:
    """Checks one decoded file key by key; a bad value is told and read as None."""

    def __init__(self, source: str, text: str) -> None:
        self.source = source
        self.problems = TomlProblems(source, text)
        self.corners = 0  # of the obstacles read so far

    def number(self, table: Mapping[str, Any], key: str, path: str, form: str = _MM,
               positive: bool = False, limit: float | None = MAX_COORDINATE_MM
               ) -> float | None:
        """A finite number; `limit` bounds its size (None: any size, e.g. a heading)."""
        if key not in table:
            self.problems.missing(path, form)
            return None
        value = table[key]
        if (isinstance(value, bool) or not isinstance(value, (int, float))
                or not math.isfinite(value) or (positive and value <= 0)):
            self.problems.expected(path, form, value)
            return None
        if limit is not None and abs(value) > limit:
            span = (f"up to {toml_number(limit)}" if positive
                    else f"from {toml_number(-limit)} to {toml_number(limit)}")
            self.problems.expected(path, f"{form} {span}", value)
            return None
        return float(value)

    def point(self, value: Any, path: str) -> tuple[float, float] | None:
        if (not isinstance(value, list) or len(value) != 2
                or any(isinstance(v, bool) or not isinstance(v, (int, float))
                       or not math.isfinite(v) for v in value)):
            self.problems.expected(path, _POINT, value)
            return None
        if any(abs(v) > MAX_COORDINATE_MM for v in value):
            limit = toml_number(MAX_COORDINATE_MM)
            self.problems.expected(path, f"{_POINT}, each from -{limit} to {limit}", value)
            return None
        return float(value[0]), float(value[1])

    def count_corners(self, corners: int, path: str) -> None:
        """Add an obstacle's corners to the world's; tell the one that passes the cap."""
        before = self.corners
        self.corners += corners
        if before <= MAX_CORNERS < self.corners:
            self.problems.add(path, f"the obstacles up to this one have {self.corners} "
                              f"corners in all; a world holds at most {MAX_CORNERS} (a box "
                              "or a wall has 4, a polygon its points)")

    def world(self, data: dict[str, Any], body_radius: float) -> World:
        problems = self.problems
        problems.unknown_keys(data, _TOP_KEYS, "", "at the top level")
        default_name = "world" if self.source.startswith("<") else Path(self.source).stem
        name = data.get("name", default_name)
        if not isinstance(name, str):
            problems.expected("name", "a string", name)
        width = self.number(data, "width", "width", _POSITIVE_MM, positive=True,
                            limit=MAX_ARENA_MM)
        height = self.number(data, "height", "height", _POSITIVE_MM, positive=True,
                             limit=MAX_ARENA_MM)
        light = data.get("light", "darkness")
        if light not in LIGHT_CONDITIONS:
            problems.not_one_of("light", LIGHT_CONDITIONS, light)
        start = self.start(data.get("start", None))
        obstacles = self.obstacles(data.get("obstacle", []), width, height)
        problems.raise_if_any(WorldError)
        world = World(name, width, height, light, start, obstacles)
        overlap = world.body_overlap(start[0], start[1], body_radius)
        if overlap is not None:
            where = ("reaches out of the arena" if overlap == "the arena wall"
                     else f"overlaps {overlap}")
            problems.add("start", f"the robot (radius {toml_number(body_radius)} mm) at "
                         f"({toml_number(start[0])}, {toml_number(start[1])}) {where}; "
                         "expected a pose clear of every obstacle and wall")
            problems.raise_if_any(WorldError)
        return world

    def start(self, value: Any) -> tuple[float, float, float] | None:
        if value is None:
            return DEFAULT_START
        if not isinstance(value, dict):
            self.problems.expected("start", "a table { x = ..., y = ..., heading = ... }",
                                   value)
            return None
        self.problems.unknown_keys(value, _START_KEYS, "start.", "in start")
        x = self.number(value, "x", "start.x")
        y = self.number(value, "y", "start.y")
        heading: float | None = DEFAULT_START[2]
        if "heading" in value:
            heading = self.number(value, "heading", "start.heading",
                                  "a number (degrees counter-clockwise from +x)", limit=None)
        if x is None or y is None or heading is None:
            return None
        return x, y, heading

    def obstacles(self, value: Any, width: float | None, height: float | None
                  ) -> tuple[Obstacle, ...] | None:
        if not (isinstance(value, list) and all(isinstance(o, dict) for o in value)):
            self.problems.expected("obstacle", "an array of tables ([[obstacle]])", value)
            return None
        if len(value) > MAX_OBSTACLES:
            self.problems.add(f"obstacle[{MAX_OBSTACLES}]", f"a world holds at most "
                              f"{MAX_OBSTACLES} obstacles; this one has {len(value)}")
            return None
        read = [self.obstacle(o, f"obstacle[{i}]", width, height) for i, o in enumerate(value)]
        return None if None in read else tuple(read)  # type: ignore[arg-type]

    def obstacle(self, table: dict[str, Any], path: str, width: float | None,
                 height: float | None) -> Obstacle | None:
        shape = table.get("shape")
        if shape is None:
            self.problems.missing(path + ".shape", _SHAPES)
            return None
        if shape not in SHAPE_KEYS:
            self.problems.not_one_of(path + ".shape", SHAPE_KEYS, shape, _SHAPE_WORDS)
            return None
        self.problems.unknown_keys(table, ("shape", *SHAPE_KEYS[shape], "surface"), path + ".",
                                   f"for a {shape}", _KEY_WORDS)
        key = path + "."
        if shape in ("box", "wall"):
            self.count_corners(4, path)
        params: dict[str, Any] | None
        if shape in ("box", "circle"):
            sizes = ("w", "h") if shape == "box" else ("r",)
            params = {name: self.number(table, name, key + name, _POSITIVE_MM, positive=True)
                      if name in sizes else self.number(table, name, key + name)
                      for name in SHAPE_KEYS[shape]}
            if None in params.values():
                params = None
        elif shape == "polygon":
            points = self.polygon_points(table, key + "points")
            params = None if points is None else {"points": points}
        else:
            params = self.wall(table, key)
        surface = self.surface(table, key + "surface")
        if params is None or surface is None:
            return None
        obstacle = Obstacle(shape, Params(params), surface)
        xmin, ymin, xmax, ymax = obstacle.bounds()
        if width is not None and height is not None and (
                xmax <= 0 or ymax <= 0 or xmin >= width or ymin >= height):
            self.problems.add(path, f"lies entirely outside the arena [0, "
                              f"{toml_number(width)}] x [0, {toml_number(height)}]")
            return None
        return obstacle

    def polygon_points(self, table: Mapping[str, Any], path: str) -> tuple | None:
        form = "a list of at least 3 [x, y] points (mm)"
        if "points" not in table:
            self.problems.missing(path, form)
            return None
        value = table["points"]
        if not isinstance(value, list) or len(value) < 3:
            self.problems.expected(path, form, value)
            return None
        if len(value) > MAX_POLYGON_POINTS:
            self.problems.add(path, f"{len(value)} points; a polygon has at most "
                              f"{MAX_POLYGON_POINTS} (split a larger outline into several)")
            return None
        self.count_corners(len(value), path)
        points = tuple(self.point(p, f"{path}[{i}]") for i, p in enumerate(value))
        if None in points:
            return None
        if not polygon_is_simple(points):
            self.problems.add(path, "edges cross or touch; expected a simple polygon "
                              "(points listed in order around it)")
            return None
        if polygon_area(points) == 0:
            self.problems.add(path, "the points enclose no area; expected a polygon with area")
            return None
        return points

    def wall(self, table: Mapping[str, Any], key: str) -> dict[str, Any] | None:
        ends = []
        for end in ("from", "to"):
            if end not in table:
                self.problems.missing(key + end, _POINT)
                ends.append(None)
            else:
                ends.append(self.point(table[end], key + end))
        if ends[0] is not None and ends[0] == ends[1]:
            self.problems.add(key + "to", f'expected a point different from "from", got '
                              f"{show(table['to'])}")
            return None
        thickness: float | None = DEFAULT_WALL_THICKNESS
        if "thickness" in table:
            thickness = self.number(table, "thickness", key + "thickness", _POSITIVE_MM,
                                    positive=True)
        if None in ends or thickness is None:
            return None
        return {"from": ends[0], "to": ends[1], "thickness": thickness}

    def surface(self, table: Mapping[str, Any], path: str) -> float | None:
        value = table.get("surface", "white")
        if isinstance(value, str) and value in SURFACE_REFLECTANCE:
            return SURFACE_REFLECTANCE[value]
        if (isinstance(value, (int, float)) and not isinstance(value, bool)
                and 0 <= value <= 1):
            return float(value)
        self.problems.expected(path, _SURFACE_FORM, value)
        return None


def _too_large(source: str, size: int) -> str:
    return (f"{source}: {size / 1e6:.1f} MB is too large for a world file; expected at most "
            f"{MAX_WORLD_BYTES / 1e6:g} MB (a world holds at most {MAX_OBSTACLES} obstacles "
            f"and {MAX_CORNERS} corners)")
