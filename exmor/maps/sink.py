"""The map level's sink: each tick's percept becomes one view of the chosen sensors.

Also keeps the odometry path for drawing under the map, thinned to one point per cell of
travel so that a long run stays a short list.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from exmor.body import KHEPERA_I, Body
from exmor.maps.base import GridMap
from exmor.maps.model import PerceptLike, check_sensors, readings_from_percept
from exmor.path import ThinnedPath

DEFAULT_SENSORS: tuple[int, ...] = (0, 1, 2, 3, 4, 5)
"""The six front sensors: the two rear ones mostly see the way the robot came."""


class MapSink:
    """Feeds `grid_map` from percepts (the `MapSink` protocol of the map level)."""

    def __init__(self, grid_map: GridMap, sensors: Sequence[int] = DEFAULT_SENSORS,
                 body: Body = KHEPERA_I) -> None:
        self.grid_map = grid_map
        self.sensors = check_sensors(sensors)
        self.body = body
        self._path = ThinnedPath(grid_map.cell)  # bounded, however long the run

    def update(self, percept: PerceptLike) -> None:
        self.grid_map.update(readings_from_percept(percept, self.body, self.sensors))
        self._path.add(float(percept.pose.x), float(percept.pose.y))

    @property
    def path_xy(self) -> np.ndarray:
        """The thinned odometry path, (n, 2) mm in the map frame."""
        return np.array(self._path, dtype=float).reshape(-1, 2)
