"""The twin's arena: a walled rectangle with obstacles, and how a world file writes it.

The format is described in docs/twin.md; `World.to_toml` writes it and
`exmor.khepera.twin.world_file` reads it (with the limits set here).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Iterator, Mapping

import numpy as np

from exmor.geometry import (Circle, Polygon, Scene, Shape, box_polygon, polygon_area,
                            polygon_is_simple, thick_segment)
from exmor.toml_text import toml_number, toml_string

LIGHT_CONDITIONS: tuple[str, ...] = ("darkness", "daylight")
"""The two rows of the paper's Table 1 that the IR model can follow."""

SURFACE_REFLECTANCE: dict[str, float] = {"white": 1.0, "black": 0.3}
"""Named surfaces. Black is a setting: matt black card returns roughly a third of white's IR."""

ARENA_WALL_REFLECTANCE = 1.0
"""The outer walls are white."""

DEFAULT_WALL_THICKNESS = 10.0
DEFAULT_START = (60.0, 60.0, 90.0)
"""Lower-left corner, facing +y along the left wall, as the paper's runs start."""

SHAPE_KEYS: dict[str, tuple[str, ...]] = {
    "box": ("x", "y", "w", "h"),
    "circle": ("x", "y", "r"),
    "polygon": ("points",),
    "wall": ("from", "to", "thickness"),
}
"""Each shape's keys, in the order `to_toml` writes them (plus `shape` and `surface`)."""

MAX_ARENA_MM = 10_000.0
"""Largest width and height: a classroom floor, 10 m a side."""

MAX_COORDINATE_MM = 100_000.0
"""Largest |coordinate| or length of an obstacle or the start (obstacles may stick out of
the arena, but not so far that the arithmetic on them loses its meaning)."""

MAX_OBSTACLES = 5_000
MAX_POLYGON_POINTS = 5_000
MAX_CORNERS = 50_000
"""Caps on a world's obstacles, one polygon's points and all corners together (a box or a
wall has 4, a polygon its points): memory and load time stay bounded (docs/twin.md quotes
what the largest accepted world costs)."""

MAX_WORLD_BYTES = 4_000_000
"""Largest world file: ample for the caps above, read and decoded in about a second."""

class Params(Mapping[str, Any]):
    """An obstacle's shape parameters: read-only and hashable, so a World can be a key."""

    def __init__(self, values: Mapping[str, Any]) -> None:
        self._values = dict(values)

    def __getitem__(self, key: str) -> Any:
        return self._values[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __hash__(self) -> int:
        return hash(frozenset(self._values.items()))

    def __repr__(self) -> str:
        return f"Params({self._values!r})"


@dataclass(frozen=True)
class Obstacle:
    """One obstacle: its shape name, its parameters (mm) and how well it reflects IR."""

    shape: str
    params: Params
    reflectance: float = 1.0

    @staticmethod
    def box(x: float, y: float, w: float, h: float, reflectance: float = 1.0) -> Obstacle:
        return Obstacle("box", Params({"x": x, "y": y, "w": w, "h": h}), reflectance)

    @staticmethod
    def circle(x: float, y: float, r: float, reflectance: float = 1.0) -> Obstacle:
        return Obstacle("circle", Params({"x": x, "y": y, "r": r}), reflectance)

    @staticmethod
    def polygon(points: Any, reflectance: float = 1.0) -> Obstacle:
        pts = tuple((float(x), float(y)) for x, y in points)
        return Obstacle("polygon", Params({"points": pts}), reflectance)

    @staticmethod
    def wall(start: Any, end: Any, thickness: float = DEFAULT_WALL_THICKNESS,
             reflectance: float = 1.0) -> Obstacle:
        values = {"from": (float(start[0]), float(start[1])),
                  "to": (float(end[0]), float(end[1])), "thickness": float(thickness)}
        return Obstacle("wall", Params(values), reflectance)

    def primitive(self) -> Shape:
        """The geometry primitive ray casting and collision use."""
        p = self.params
        if self.shape == "box":
            return box_polygon(p["x"], p["y"], p["w"], p["h"])
        if self.shape == "circle":
            return Circle(p["x"], p["y"], p["r"])
        if self.shape == "polygon":
            return Polygon(tuple(p["points"]))
        if self.shape == "wall":
            return thick_segment(p["from"], p["to"], p["thickness"])
        raise ValueError(f"unknown shape {self.shape!r}")

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the shape."""
        shape = self.primitive()
        if isinstance(shape, Circle):
            return shape.x - shape.r, shape.y - shape.r, shape.x + shape.r, shape.y + shape.r
        xs, ys = zip(*shape.points)
        return min(xs), min(ys), max(xs), max(ys)


@dataclass(frozen=True)
class World:
    """The arena [0, width] x [0, height] (walled), its obstacles, light and start pose."""

    name: str
    width: float
    height: float
    light: str = "darkness"
    start: tuple[float, float, float] = DEFAULT_START  # x mm, y mm, heading degrees ccw
    obstacles: tuple[Obstacle, ...] = field(default=())

    def __post_init__(self) -> None:
        if not (self.width > 0 and self.height > 0):
            raise ValueError(f"arena size must be positive, got {self.width} x {self.height}")
        if self.light not in LIGHT_CONDITIONS:
            raise ValueError(f"light must be one of {LIGHT_CONDITIONS}, got {self.light!r}")
        object.__setattr__(self, "obstacles", tuple(self.obstacles))
        object.__setattr__(self, "start", tuple(float(v) for v in self.start))

    @property
    def start_pose(self) -> tuple[float, float, float]:
        """The start as the program computes with it: x mm, y mm, heading rad (`start` keeps
        the world file's degrees, to be written back as they were given)."""
        x, y, heading = self.start
        return x, y, math.radians(heading)

    @cached_property
    def geometry(self) -> Scene:
        """Obstacles and outer walls as arrays, built once; index i = obstacles[i]."""
        return Scene([o.primitive() for o in self.obstacles], arena=(self.width, self.height))

    @cached_property
    def reflectances(self) -> np.ndarray:
        """Reflectance per scene index: the obstacles, then the outer walls."""
        return np.array([o.reflectance for o in self.obstacles] + [ARENA_WALL_REFLECTANCE])

    def occupied(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """Which points (mm) are solid: inside an obstacle or outside the arena."""
        return self.geometry.occupied(xs, ys)

    def describe_index(self, index: int) -> str:
        """'obstacle[2] (circle)' or 'the arena wall', for messages."""
        if 0 <= index < len(self.obstacles):
            return f"obstacle[{index}] ({self.obstacles[index].shape})"
        return "the arena wall"

    def body_overlap(self, x: float, y: float, radius: float) -> str | None:
        """What a round body at (x, y) would overlap, or None if it stands clear."""
        dist, index = self.geometry.clearance(x, y)
        if dist[0] >= radius:
            return None
        return self.describe_index(int(index[0]))

    def to_toml(self) -> str:
        """This world in the file format `parse_world` reads."""
        x, y, heading = self.start
        lines = [
            f"name = {toml_string(self.name)}",
            f"width = {toml_number(self.width)}",
            f"height = {toml_number(self.height)}",
            f"light = {toml_string(self.light)}",
            f"start = {{ x = {toml_number(x)}, y = {toml_number(y)}, "
            f"heading = {toml_number(heading)} }}",
        ]
        for obstacle in self.obstacles:
            lines += ["", "[[obstacle]]", f"shape = {toml_string(obstacle.shape)}"]
            for key in SHAPE_KEYS[obstacle.shape]:
                lines.append(f"{key} = {_toml_value(obstacle.params[key])}")
            lines.append(f"surface = {_surface_text(obstacle.reflectance)}")
        return "\n".join(lines) + "\n"


def _toml_value(value: Any) -> str:
    """A shape parameter as the file holds it: a number, or a list of them."""
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return toml_number(value)


def _surface_text(reflectance: float) -> str:
    for name, value in SURFACE_REFLECTANCE.items():
        if reflectance == value:
            return toml_string(name)
    return toml_number(reflectance)
