"""Elfes 1987: the evidence profiles and the four combination steps of one view."""

import math

import numpy as np
import pytest

from exmor.maps import Reading, SensorModel, make_map
from exmor.maps.elfes import display_value, empty_evidence, occupied_evidence

MODEL = SensorModel(cone_width_deg=30.0, range_error=5.0, max_range=60.0, min_range=0.0)
DEG = math.pi / 180


@pytest.mark.parametrize("delta, theta_deg, expected", [
    (0.0, 0.0, 1.0),
    (17.5, 0.0, 0.75),  # R - eps = 35: (1 - 0.5^2)
    (17.5, 7.5, 0.75 * 0.75),  # 2*7.5/30 = 0.5: (1 - 0.5^2) again
    (35.0, 0.0, 0.0),  # the end of the empty region
    (10.0, 15.0, 0.0),  # the cone's edge
    (36.0, 0.0, 0.0),  # past R - eps
    (10.0, 16.0, 0.0),  # outside the cone
])
def test_empty_profile(delta, theta_deg, expected):
    value = empty_evidence(delta, theta_deg * DEG, 40.0 - 5.0, MODEL)
    assert float(value) == pytest.approx(expected)


@pytest.mark.parametrize("delta, theta_deg, expected", [
    (40.0, 0.0, 1.0),
    (42.5, 0.0, 0.75),
    (37.5, 7.5, 0.75 * 0.75),
    (45.0, 0.0, 0.0),
    (46.0, 0.0, 0.0),
    (40.0, 15.5, 0.0),
])
def test_occupied_profile(delta, theta_deg, expected):
    assert float(occupied_evidence(delta, theta_deg * DEG, 40.0, MODEL)) == \
        pytest.approx(expected)


def test_empty_profile_with_a_minimum_range():
    model = SensorModel(min_range=10.0)
    # (1 - ((20 - 10) / (30 - 10))^2) = 0.75; nothing nearer than R_min.
    assert float(empty_evidence(20.0, 0.0, 30.0, model)) == pytest.approx(0.75)
    assert float(empty_evidence(5.0, 0.0, 30.0, model)) == 0.0


def test_no_empty_region_when_the_reading_is_within_eps_of_r_min():
    # R = 12, eps = 5: R - eps = 7 <= R_min = 10. The guard: no division by <= 0.
    model = SensorModel(min_range=10.0)
    with np.errstate(all="raise"):
        assert float(empty_evidence(8.0, 0.0, 12.0 - 5.0, model)) == 0.0
    grid = make_map("elfes", model=model)
    grid.update([Reading(0.0, 0.0, 0.0, 12.0)])
    assert grid.layers()["emp"].max() == 0.0
    assert grid.layers()["occ"].max() > 0.0


def test_the_short_ir_reading_without_empty_region_still_marks_its_arc():
    grid = make_map("elfes")
    grid.update([Reading(2.5, 2.5, 0.0, 4.0)])  # R - eps < 0 = R_min
    layers = grid.layers()
    assert layers["emp"].max() == 0.0
    assert layers["occ"].sum() == pytest.approx(1.0)


def test_step_1_then_3_for_one_reading():
    grid = make_map("elfes")
    reading = Reading(0.0, 0.0, 0.0, 40.0)
    grid.update([reading])
    layers, image = grid.layers(), grid.probability_image()
    xs, ys = image.centres()
    delta, theta = np.hypot(xs, ys), np.arctan2(ys, xs)
    expected_emp = empty_evidence(delta, theta, 35.0, MODEL)
    assert np.allclose(layers["emp"], expected_emp)
    # With nothing known before, each arc cell gets p_O normalised over the arc.
    p_o = occupied_evidence(delta, theta, 40.0, MODEL)
    assert layers["occ"].sum() == pytest.approx(1.0)
    assert np.allclose(layers["occ"], p_o / p_o.sum())


def test_a_second_identical_view_combines_as_independent_evidence():
    grid = make_map("elfes")
    reading = Reading(1.0, 2.0, 0.3, 40.0)
    grid.update([reading])
    first = grid.layers()
    grid.update([reading])
    second = grid.layers()
    assert np.allclose(second["emp"], 1 - (1 - first["emp"]) ** 2)
    assert np.allclose(second["occ"], 1 - (1 - first["occ"]) ** 2)


def test_step_2_weighs_an_arc_by_this_views_empty_evidence():
    # Reading A's arc at 40 mm ahead; reading B, from the side, sees empty space over
    # part of that arc in the same view. The arc's occupied mass moves off B's region.
    a = Reading(0.0, 0.0, 0.0, 40.0)
    b = Reading(40.0, -40.0, math.pi / 2, math.inf)  # looks up through x = 40, clears
    extent = (-100.0, -100.0, 100.0, 100.0)
    alone = make_map("elfes", storage="static", extent=extent)
    together = make_map("elfes", storage="static", extent=extent)
    alone.update([a])
    together.update([a, b])
    occ_alone = alone.layers()["occ"]
    image = together.probability_image()
    emp, occ = together.layers()["emp"], together.layers()["occ"]
    assert occ.sum() == pytest.approx(1.0)  # still normalised over the arc
    arc = occ_alone > 0
    xs, ys = image.centres()
    delta, theta = np.hypot(xs, ys), np.arctan2(ys, xs)
    weighed = occupied_evidence(delta, theta, 40.0, MODEL) * (1 - emp)
    assert np.allclose(occ[arc], weighed[arc] / weighed[arc].sum())
    cleared = arc & (emp > 0.5)
    assert cleared.any() and np.all(occ[cleared] < occ_alone[cleared])


def test_an_arc_entirely_known_empty_adds_no_occupancy():
    # A sensor on a cell centre gives that cell p_E = 1 (delta = 0, theta = 0): Emp = 1.
    grid = make_map("elfes")
    grid.update([Reading(2.5, 2.5, 0.0, math.inf)])
    assert grid.layers()["emp"].max() == 1.0
    with np.errstate(all="raise"):  # the normalisation must not divide by zero
        grid.update([Reading(2.5, 2.5, 0.0, 0.0)])  # its arc is just that cell
    assert grid.layers()["occ"].max() == 0.0


def test_display_value_is_occ_where_it_wins_else_minus_emp():
    emp = np.array([0.0, 0.3, 0.8, 0.5])
    occ = np.array([0.0, 0.6, 0.2, 0.5])
    assert display_value(emp, occ).tolist() == [0.0, 0.6, -0.8, 0.5]


def test_probability_view_of_the_display_value():
    grid = make_map("elfes")
    grid.update([Reading(0.0, 0.0, 0.0, 40.0)])
    value, prob = grid.value_image(), grid.probability_image().prob
    assert np.allclose(prob, (1 + value) / 2)
    assert value.min() >= -1 and value.max() <= 1
    assert np.all(prob[~grid.known_mask()] == 0.5)


def test_angles_are_radians_a_reading_north_clears_north():
    grid = make_map("elfes")
    grid.update([Reading(0.0, 0.0, math.pi / 2, math.inf)])
    image = grid.probability_image()
    xs, ys = image.centres()
    cleared = image.prob < 0.5
    assert cleared.any()
    assert np.all(ys[cleared] > 0) and np.all(np.abs(xs[cleared]) < ys[cleared])
