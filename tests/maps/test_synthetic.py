"""A robot drives along a straight wall; readings come from geometry (no twin).

Each reading is what an ideal cone sensor sees: the nearest point of the wall within its
cone. Every method must map the wall to F1 >= 0.8 with one cell of tolerance.
"""

import math

import numpy as np
import pytest

from exmor.maps import METHODS, MapSink, SensorModel, make_map
from exmor.maps.scoring import observable_mask, score_map, truth_image
from tests.maps.helpers import wall_percept

WALL_Y = (45.0, 50.0)  # a 5 mm thick wall, 45 mm to the left of the robot's track
WALL_X = (-200.0, 500.0)
MODEL = SensorModel()
REACH = 25.0 + MODEL.max_range  # sensor circle + range: what the robot can observe


def wall(xs, ys):
    return (ys >= WALL_Y[0]) & (ys <= WALL_Y[1]) & (xs >= WALL_X[0]) & (xs <= WALL_X[1])


def drive_along_the_wall(method, sensors, storage="dynamic"):
    extent = (-150.0, -150.0, 450.0, 150.0) if storage == "static" else None
    grid = make_map(method, storage=storage, extent=extent, model=MODEL)
    sink = MapSink(grid, sensors=sensors)
    for x in np.arange(0.0, 300.0, 2.0):  # 2 mm per tick, heading along +x
        sink.update(wall_percept(float(x), 0.0, 0.0, WALL_Y[0], WALL_X, MODEL))
    image = grid.probability_image()
    truth = truth_image(image, wall)
    observable = observable_mask(image, sink.path_xy, REACH)
    return grid, score_map(image.prob, truth, observable)


# The 45° sensors are left out here: Borenstein & Koren put the hit on the sensor's axis,
# and at 45° incidence the cone's nearest point is off the axis, so the hit lands two
# cells in front of the wall (a property of the method; see the next test).
SIDE_AND_FRONT = (0, 2, 3, 5)


@pytest.mark.parametrize("storage", ["dynamic", "static"])
@pytest.mark.parametrize("method", METHODS)
def test_every_method_maps_the_wall(method, storage):
    grid, scores = drive_along_the_wall(method, SIDE_AND_FRONT, storage)
    assert scores.f1_tol >= 0.8, scores.to_json()
    assert scores.recall_tol >= 0.8 and scores.coverage > 0.4
    assert grid.dropped == 0 and grid.updates == 150


@pytest.mark.parametrize("method", ["beckerman-oblow", "log-odds"])
def test_the_oblique_sensors_too_where_the_method_spreads_a_cone(method):
    _, scores = drive_along_the_wall(method, (0, 1, 2, 3, 4, 5))
    assert scores.f1_tol >= 0.8, scores.to_json()


def test_relabelling_resolves_the_oblique_sensors_overhang():
    grid, _ = drive_along_the_wall("beckerman-oblow", (0, 1, 2, 3, 4, 5))
    raw, resolved = grid.raw_label_image(), grid.value_image()
    conflicts_before = int(np.count_nonzero(raw == 3))
    conflicts_after = int(np.count_nonzero(resolved == 3))
    assert conflicts_before > 0 and conflicts_after < conflicts_before / 2
