"""Grid maps built from the IR readings and the odometry pose (the paper's section 3.2).

Three methods the paper cites, and a fourth for comparison, behind one interface
(`GridMap`): Elfes 1987 (two evidence arrays), Beckerman & Oblow 1990 (labels and a
relabelling pass), Borenstein & Koren 1990/91 (the histogram grid, HIMM) and the log-odds
grid. Each keeps its cells in static storage (a fixed extent) or dynamic storage (tiles
that grow with the robot's travels). `make_map` builds one by name; `MapSink` feeds it from
the map level; `scoring` compares a map with the ground truth; `export` saves it as PNG,
PGM + YAML (ROS map_server) or NPZ.

Imports only the standard library, numpy and exmor's leaf modules: the maps sit below the
behaviours and know nothing of the robot link.
"""

from __future__ import annotations

from exmor.maps.base import GridMap, MapImage
from exmor.maps.elfes import ElfesMap
from exmor.maps.histogram import HistogramMap
from exmor.maps.labels import LabelMap
from exmor.maps.logodds import LogOddsMap
from exmor.maps.model import Reading, SensorModel, readings_from_percept
from exmor.maps.sink import MapSink
from exmor.maps.storage import STORAGES

METHODS: tuple[str, ...] = ("elfes", "beckerman-oblow", "borenstein-koren", "log-odds")

_CLASSES: dict[str, type[GridMap]] = {
    "elfes": ElfesMap,
    "beckerman-oblow": LabelMap,
    "borenstein-koren": HistogramMap,
    "log-odds": LogOddsMap,
}


def make_map(method: str, *, storage: str = "dynamic", cell: float = 5.0,
             extent: tuple[float, float, float, float] | None = None,
             model: SensorModel = SensorModel()) -> GridMap:
    """A new, empty map of `method` ("elfes", "beckerman-oblow", "borenstein-koren" or
    "log-odds") in `storage` ("dynamic", or "static" with an extent
    (x_min, y_min, x_max, y_max) in mm of the map frame), with cells of `cell` mm."""
    cls = _CLASSES.get(method)
    if cls is None:
        raise ValueError(f"unknown map method {method!r}; choose one of {', '.join(METHODS)}")
    if storage not in STORAGES:
        raise ValueError(f"unknown map storage {storage!r}; choose one of "
                         f"{', '.join(STORAGES)}")
    return cls(storage=storage, cell=cell, extent=extent, model=model)


__all__ = [
    "METHODS", "STORAGES", "GridMap", "MapImage", "MapSink", "Reading", "SensorModel",
    "make_map", "readings_from_percept",
]
