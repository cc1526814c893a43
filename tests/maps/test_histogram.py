"""Borenstein & Koren's histogram grid: +3 / -1 on one ray, and the growth-rate operator."""

import math

import numpy as np
import pytest

from exmor.maps import Reading, SensorModel, make_map
from exmor.maps.histogram import grow

EXTENT = (-100.0, -100.0, 100.0, 100.0)


def himm():
    return make_map("borenstein-koren", storage="static", extent=EXTENT)


def value_at(grid, x, y):
    image = grid.probability_image()
    col, row = int((x - image.x0) // image.cell), int((y - image.y0) // image.cell)
    return int(grid.value_image()[row, col]), bool(grid.known_mask()[row, col])


def set_cell(grid, x, y, value):
    store = grid.store  # static: the whole extent as arrays
    col, row = store.cell_of(x) - store.ix0, store.cell_of(y) - store.iy0
    store.arrays["certainty"][row, col] = value
    store.arrays["touched"][row, col] = True


def test_an_isolated_cell_goes_0_3_6_up_to_15():
    grid = himm()
    reading = Reading(2.5, 2.5, 0.0, 20.0)  # hits the cell at x 20..25
    seen = []
    for _ in range(7):
        grid.update([reading])
        seen.append(value_at(grid, 22.5, 2.5)[0])
    assert seen == [3, 6, 9, 12, 15, 15, 15]


def test_a_first_hit_next_to_a_cell_of_10_goes_straight_to_8():
    grid = himm()
    set_cell(grid, 22.5, 7.5, 10)  # the neighbour above the cell to be hit
    grid.update([Reading(2.5, 2.5, 0.0, 20.0)])
    assert value_at(grid, 22.5, 2.5)[0] == 3 + 5
    assert value_at(grid, 22.5, 7.5)[0] == 10  # neighbours are read, not changed


def test_growth_operator_by_hand():
    padded = np.zeros((5, 5), dtype=np.int16)  # 3 x 3 cells with a border of zeros
    certainty, centre, corner = padded[1:-1, 1:-1], np.array([12]), np.array([6])
    certainty[1, 1] = 3
    assert grow(padded.reshape(-1), centre, 5).tolist() == [3]
    certainty[0, 0], certainty[2, 1] = 10, 3  # 0.5 * 13 = 6.5, rounded down
    assert grow(padded.reshape(-1), centre, 5).tolist() == [9]
    certainty[:] = 12
    assert grow(padded.reshape(-1), np.array([12, 6]), 5).tolist() == [15, 15]
    certainty[:] = 2  # the corner has three neighbours; the border beyond counts as 0
    assert grow(padded.reshape(-1), corner, 5).tolist() == [2 + 3]


def test_the_line_to_the_hit_loses_one_clipped_at_zero():
    grid = himm()
    for x in (7.5, 12.5):
        set_cell(grid, x, 2.5, 5)
    grid.update([Reading(2.5, 2.5, 0.0, 20.0)])
    assert value_at(grid, 2.5, 2.5) == (0, True)  # the sensor's own cell, on the line
    assert value_at(grid, 7.5, 2.5) == (4, True)
    assert value_at(grid, 12.5, 2.5) == (4, True)
    assert value_at(grid, 17.5, 2.5) == (0, True)
    assert value_at(grid, 2.5, 12.5) == (0, False)  # off the ray: untouched, unknown


@pytest.mark.parametrize("distance", [math.inf, 60.5, 200.0])
def test_nothing_seen_decrements_the_ray_only(distance):
    grid = himm()
    for x in np.arange(2.5, 80, 5.0):
        set_cell(grid, float(x), 2.5, 2)
    grid.update([Reading(2.5, 2.5, 0.0, distance)])
    values = grid.value_image()
    assert values.max() == 2  # nothing was incremented
    assert value_at(grid, 57.5, 2.5)[0] == 1  # out to max_range = 60 mm
    assert value_at(grid, 67.5, 2.5)[0] == 2  # not beyond


def test_probability_view():
    grid = himm()
    reading = Reading(2.5, 2.5, 0.0, 20.0)
    for _ in range(2):
        grid.update([reading])
    prob = grid.probability_image().prob
    values, known = grid.value_image(), grid.known_mask()
    assert np.allclose(prob[known], values[known] / 15)
    assert np.all(prob[~known] == 0.5)
    assert prob[known].max() == pytest.approx(6 / 15) and prob[known].min() == 0.0


def test_one_view_does_not_depend_on_the_order_of_its_sensors():
    a = Reading(2.5, 2.5, 0.0, 20.0)
    b = Reading(22.5, -20.0, math.pi / 2, 30.0)  # its line crosses a's hit cell
    c = Reading(30.0, 30.0, -2.0, math.inf)
    first, second = himm(), himm()
    first.update([a, b, c])
    second.update([c, b, a])
    assert np.array_equal(first.value_image(), second.value_image())
    assert value_at(first, 22.5, 2.5)[0] == 3  # -1 from b's line and +3 from a: 0 -> 3


def test_no_evidence_nearer_than_the_minimum_range():
    grid = make_map("borenstein-koren", storage="static", extent=EXTENT,
                    model=SensorModel(min_range=10.0))
    for x in (2.5, 7.5, 12.5):
        set_cell(grid, x, 2.5, 5)
    grid.update([Reading(2.5, 2.5, 0.0, 20.0)])
    assert [value_at(grid, x, 2.5)[0] for x in (2.5, 7.5, 12.5, 17.5, 22.5)] == \
        [5, 5, 4, 0, 3]  # t = 0..10 untouched; the cell at x 10..15 from t = 10 on
    grid.update([Reading(2.5, 2.5, 0.0, 5.0)])  # a hit nearer than min_range: ignored
    assert value_at(grid, 7.5, 2.5)[0] == 5
