"""Mapping in a run: the map level's settings, and the map scored against the twin's truth."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from exmor.body import KHEPERA_I, Body
from exmor.geometry import Scene, from_frame, into_frame
from exmor.maps import METHODS, MapSink, SensorModel, make_map
from exmor.maps.raster import grow, region_of
from exmor.maps.scoring import observable_mask, score_map, truth_image
from exmor.session.options import MapOptions


@dataclass(frozen=True)
class MapSettings:
    method: str = "elfes"
    storage: str = "dynamic"
    cell: float = 5.0  # mm
    sensors: tuple[int, ...] = (0, 1, 2, 3, 4, 5)
    extent: tuple[float, float, float, float] | None = None  # static storage, start frame
    model: SensorModel = SensorModel()
    out: Path | None = None  # .png, .pgm (+ .yaml) or .npz written when the run ends

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"unknown map method {self.method!r}; choose one of "
                             f"{', '.join(METHODS)}")
        if not (math.isfinite(self.cell) and 0.5 <= self.cell <= 100):
            raise ValueError(f"the cell size must be 0.5..100 mm, got {self.cell:g}")
        if not self.sensors or any(s not in range(8) for s in self.sensors):
            raise ValueError(f"map sensors are 0..7, got {list(self.sensors)}")
        if self.out is not None and self.out.suffix.lower() not in (".png", ".pgm", ".npz"):
            raise ValueError(f"--map-out {self.out}: the name must end in .png, .pgm or .npz")

    @classmethod
    def from_options(cls, options: MapOptions, **overrides: Any) -> MapSettings:
        """The settings of the options file's [map] table, some replaced (e.g. by flags)."""
        values: dict[str, Any] = {"method": options.method, "storage": options.storage,
                                  "cell": options.cell, "sensors": tuple(options.sensors)}
        values.update({k: v for k, v in overrides.items() if v is not None})
        return cls(**values)

    def make_sink(self, world_extent: tuple[float, float] | None = None,
                  body: Body = KHEPERA_I) -> MapSink:
        """A map and its sink for a robot of `body` (where its sensors sit); a static map
        without an extent covers the world around the start (twice its size, so any start
        fits) or 2 m x 2 m on a robot."""
        extent = self.extent
        if self.storage == "static" and extent is None:
            w, h = world_extent or (1000.0, 1000.0)
            size = max(w, h)
            extent = (-size, -size, size, size)
        grid = make_map(self.method, storage=self.storage, cell=self.cell, extent=extent,
                        model=self.model)
        return MapSink(grid, self.sensors, body)

    def describe(self) -> dict[str, Any]:
        return {"method": self.method, "storage": self.storage, "cell": self.cell,
                "sensors": list(self.sensors)}


def map_report(settings: MapSettings, sink: MapSink, *, world=None,
               start_world_pose: tuple[float, float, float] | None = None,
               true_path: list[tuple[float, float]] | None = None) -> dict[str, Any]:
    """The `map` object of a run's result: settings, counts, and on the twin the scores."""
    grid = sink.grid_map
    report: dict[str, Any] = settings.describe()
    report.update({"updates": grid.updates, "dropped": grid.dropped, "scores": None})
    if world is None or start_world_pose is None or not true_path:
        return report
    image = grid.probability_image()

    def occupied(xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        return world.occupied(*from_frame(xs, ys, start_world_pose))

    truth = truth_image(image, occupied)
    reach = sink.body.sensor_radius + settings.model.max_range
    observable = observable_mask(image, np.array(true_path, dtype=float), reach)
    scores = score_map(image.prob, truth, observable, grid.known_mask())
    report["scores"] = scores.to_json()
    return report


FOUND_SHARE = 0.5
"""An obstacle counts as found when the map marks this share of its outline occupied..."""

FOUND_TOLERANCE_MM = 20.0
"""...within this distance: about what the IR sensors get wrong (a dark surface reads
farther than it is, so its walls land inside it)."""


def exploration_coverage(sink: MapSink, world, start_world_pose: tuple[float, float, float],
                         ) -> dict[str, Any]:
    """How much of the arena an exploration saw, against the twin's truth.

    `coverage`: the share of the reachable free area (the free cells connected to the
    start, on a raster of the map's cell size over the arena) that the map knows.
    `obstacles`: per obstacle the share of its outline the map marks occupied (within
    `FOUND_TOLERANCE_MM`), and how many reach `FOUND_SHARE`.
    """
    grid = sink.grid_map
    image = grid.probability_image()
    known = np.asarray(grid.known_mask(), dtype=bool)
    occupied_map = (np.nan_to_num(image.prob, nan=0.5) > 0.5) & known
    cell = image.cell
    nx, ny = max(1, int(math.ceil(world.width / cell))), max(1, int(math.ceil(world.height / cell)))
    wx, wy = np.meshgrid((np.arange(nx) + 0.5) * cell, (np.arange(ny) + 0.5) * cell)
    x0, y0, _ = start_world_pose
    mx, my = into_frame(wx, wy, start_world_pose)  # world -> start (map) frame
    col = np.floor((mx - image.x0) / cell).astype(int)
    row = np.floor((my - image.y0) / cell).astype(int)
    inside = (col >= 0) & (row >= 0) & (col < known.shape[1]) & (row < known.shape[0])

    def lookup(mask: np.ndarray) -> np.ndarray:
        out = np.zeros(wx.shape, dtype=bool)
        out[inside] = mask[row[inside], col[inside]]
        return out

    seen = lookup(known)
    solid = world.occupied(wx, wy)
    reachable = region_of(~solid, min(max(int(y0 // cell), 0), ny - 1),
                          min(max(int(x0 // cell), 0), nx - 1))
    total = int(reachable.sum())
    coverage = round(float((seen & reachable).sum()) / total, 4) if total else None

    marked = grow(lookup(occupied_map), max(1, math.ceil(FOUND_TOLERANCE_MM / cell)))
    near_reachable = grow(reachable, 1)
    shares = []
    for obstacle in world.obstacles:
        # Only the raster under the obstacle's box (and a cell around it) can be inside it.
        x_min, y_min, x_max, y_max = obstacle.bounds()
        cols = slice(max(0, math.floor(x_min / cell - 0.5) - 1),
                     max(0, min(nx, math.ceil(x_max / cell - 0.5) + 2)))
        rows = slice(max(0, math.floor(y_min / cell - 0.5) - 1),
                     max(0, min(ny, math.ceil(y_max / cell - 0.5) + 2)))
        own = Scene([obstacle.primitive()]).occupied(wx[rows, cols], wy[rows, cols])
        outline = own & near_reachable[rows, cols]
        n = int(outline.sum())
        shares.append(round(float((outline & marked[rows, cols]).sum()) / n, 3) if n else None)
    found = sum(1 for share in shares if share is not None and share >= FOUND_SHARE)
    return {"coverage": coverage,
            "obstacles": {"total": len(shares), "found": found, "outline_marked": shares}}
