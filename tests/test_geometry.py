"""Shapes and the vectorised queries: rays, clearance, overlap, rasterising."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from exmor.geometry import (NO_HIT, Circle, LocalView, Polygon, Scene, box_polygon,
                            polygon_area, polygon_is_simple, thick_segment)


def ray(scene: Scene, x: float, y: float, angle_deg: float):
    a = math.radians(angle_deg)
    hits = scene.cast_rays(np.array([[x, y]]), np.array([[math.cos(a), math.sin(a)]]))
    return float(hits.distance[0]), int(hits.index[0]), float(hits.cosine[0])


def test_ray_hits_a_box_face_head_on():
    scene = Scene([box_polygon(10, -5, 10, 10)])
    assert ray(scene, 0, 0, 0) == pytest.approx((10.0, 0, 1.0))


def test_oblique_ray_reports_longer_distance_and_incidence_cosine():
    scene = Scene([box_polygon(10, -100, 10, 200)])
    distance, index, cosine = ray(scene, 0, 0, 60)
    assert distance == pytest.approx(20.0)
    assert index == 0
    assert cosine == pytest.approx(0.5)


def test_ray_hits_a_circle_off_centre():
    scene = Scene([Circle(10, 0, 2)])
    assert ray(scene, 0, 0, 0) == pytest.approx((8.0, 0, 1.0))
    distance, _, cosine = ray(scene, 0, 1, 0)
    assert distance == pytest.approx(10 - math.sqrt(3))
    assert cosine == pytest.approx(math.sqrt(3) / 2)


def test_ray_from_inside_a_circle_reports_where_it_leaves():
    assert ray(Scene([Circle(0, 0, 5)]), 1, 0, 0) == pytest.approx((4.0, 0, 1.0))


def test_ray_that_misses_everything():
    distance, index, cosine = ray(Scene([Circle(10, 10, 1), box_polygon(-20, 5, 3, 3)]), 0, 0, 0)
    assert math.isinf(distance) and index == NO_HIT and cosine == 0.0


def test_nearest_of_several_shapes_wins_and_keeps_its_index():
    scene = Scene([box_polygon(50, -5, 5, 10), Circle(30, 0, 3), box_polygon(20, 10, 5, 5)])
    assert ray(scene, 0, 0, 0)[:2] == pytest.approx((27.0, 1))
    assert ray(scene, 40, 0, 0)[:2] == pytest.approx((10.0, 0))


def test_arena_walls_stop_rays_with_their_own_index():
    scene = Scene([Circle(500, 500, 10)], arena=(100, 50))
    distance, index, cosine = ray(scene, 20, 10, 180)
    assert (distance, index, cosine) == pytest.approx((20.0, scene.arena_index, 1.0))
    assert scene.arena_index == 1


def test_ray_parallel_to_an_edge_sees_the_next_edge_not_a_phantom_hit():
    scene = Scene([box_polygon(0, 0, 10, 10)])
    # Along the line of the bottom edge, from its left: meets the box's corner region.
    distance, _, _ = ray(scene, -5, 0, 0)
    assert distance == pytest.approx(5.0)
    distance, _, _ = ray(scene, -5, -1, 0)  # just below: misses
    assert math.isinf(distance)


def test_many_rays_at_once_match_one_by_one():
    scene = Scene([box_polygon(30, 30, 40, 20), Circle(-30, 10, 8)], arena=(200, 150))
    rng = np.random.default_rng(3)
    origins = np.column_stack([rng.uniform(-50, 20, 50), rng.uniform(-10, 10, 50)])
    angles = rng.uniform(0, 2 * np.pi, 50)
    dirs = np.column_stack([np.cos(angles), np.sin(angles)])
    hits = scene.cast_rays(origins, dirs)
    for k in range(50):
        one = scene.cast_rays(origins[k:k + 1], dirs[k:k + 1])
        assert one.distance[0] == hits.distance[k] and one.index[0] == hits.index[k]


def test_clearance_of_points_around_a_box_and_inside_it():
    scene = Scene([box_polygon(0, 0, 10, 10)])
    dist, index = scene.clearance([15, 13, 5], [5, 14, 5])
    assert dist == pytest.approx([5.0, 5.0, 0.0])
    assert list(index) == [0, 0, 0]


def test_clearance_counts_the_outside_of_the_arena_as_solid():
    scene = Scene([], arena=(100, 50))
    dist, index = scene.clearance([10, -1, 50], [20, 20, 49])
    assert dist == pytest.approx([10.0, 0.0, 1.0])
    assert list(index) == [0, 0, 0]  # arena_index of an empty scene is 0


def test_circle_overlap_touching_is_not_overlapping():
    scene = Scene([box_polygon(100, 50, 10, 100)], arena=(300, 200))
    assert not scene.circle_overlaps(90, 100, 10)
    assert scene.circle_overlaps(90.01, 100, 10)
    assert scene.circle_overlaps(9, 100, 10)  # reaches through the left arena wall
    assert not scene.circle_overlaps(10, 100, 10)
    assert Scene([Circle(0, 0, 5)]).circle_overlaps(0, 0, 1)  # entirely inside


def test_occupied_rasterises_box_circle_concave_polygon_and_outside():
    l_shape = Polygon(((0, 0), (40, 0), (40, 10), (10, 10), (10, 40), (0, 40)))
    scene = Scene([l_shape, Circle(70, 30, 5)], arena=(100, 60))
    xs = np.array([5, 35, 35, 70, 70, 90, -1, 50])
    ys = np.array([35, 5, 35, 30, 36, 55, 30, 61])
    assert scene.occupied(xs, ys).tolist() == [True, True, False, True, False, False, True,
                                               True]


def test_occupied_keeps_the_grid_shape():
    scene = Scene([box_polygon(0, 0, 5, 5)], arena=(10, 10))
    gx, gy = np.meshgrid(np.arange(10) + 0.5, np.arange(10) + 0.5)
    grid = scene.occupied(gx, gy)
    assert grid.shape == (10, 10)
    assert grid.sum() == 25 and grid[:5, :5].all()


def test_thick_segment_covers_its_ends_by_half_the_thickness():
    wall = thick_segment((0, 0), (100, 0), 10)
    xs, ys = zip(*wall.points)
    assert (min(xs), max(xs), min(ys), max(ys)) == pytest.approx((-5, 105, -5, 5))
    with pytest.raises(ValueError):
        thick_segment((1, 1), (1, 1), 10)


def test_polygon_area_and_simplicity():
    square = [(0, 0), (10, 0), (10, 10), (0, 10)]
    assert polygon_area(square) == pytest.approx(100)
    assert polygon_area(square[::-1]) == pytest.approx(-100)
    assert polygon_is_simple(square)
    assert not polygon_is_simple([(0, 0), (10, 10), (10, 0), (0, 10)])  # bow-tie
    assert not polygon_is_simple([(0, 0), (10, 0), (5, 0), (5, 5)])  # folds back on itself


def test_outline_distance_equals_clearance_outside_shapes():
    scene = Scene([box_polygon(0, 0, 10, 10), Circle(40, 40, 5)], arena=(100, 100))
    xs, ys = np.array([20, 40, 60, 3]), np.array([5, 50, 20, 90])
    assert scene.outline_distance(xs, ys) == pytest.approx(scene.clearance(xs, ys)[0])


def test_local_view_answers_like_the_whole_scene_nearby():
    shapes = [box_polygon(30 * i, 20 * (i % 3), 12, 8) for i in range(12)] + [Circle(200, 50, 9)]
    scene = Scene(shapes, arena=(400, 120))
    view = LocalView(scene, reach=90, slack=30)
    rng = np.random.default_rng(0)
    for _ in range(40):
        x, y = rng.uniform(0, 400), rng.uniform(0, 120)
        local = view.around(x, y)
        assert len(local.shapes) <= len(shapes)
        angles = rng.uniform(0, 2 * np.pi, 20)
        origins = np.full((20, 2), (x, y))
        dirs = np.column_stack([np.cos(angles), np.sin(angles)])
        whole, part = scene.cast_rays(origins, dirs), local.cast_rays(origins, dirs)
        near = whole.distance < view.trusted
        assert np.array_equal(whole.distance[near], part.distance[near])
        assert np.array_equal(whole.index[near], part.index[near])


@settings(max_examples=60, deadline=None)
@given(st.floats(-40, 140), st.floats(-40, 90), st.floats(0, 2 * math.pi))
def test_a_ray_ends_on_an_outline_and_crosses_nothing_before(x, y, angle):
    scene = Scene([box_polygon(20, 10, 30, 20), Circle(80, 40, 10),
                   Polygon(((0, 60), (30, 70), (10, 80)))], arena=(120, 90))
    if scene.occupied(np.array([x]), np.array([y]))[0]:
        return
    d = np.array([[math.cos(angle), math.sin(angle)]])
    hit = scene.cast_rays(np.array([[x, y]]), d)
    t = float(hit.distance[0])
    assert math.isfinite(t)  # the arena encloses everything
    end = np.array([x, y]) + t * d[0]
    assert scene.outline_distance(end[:1], end[1:])[0] == pytest.approx(0, abs=1e-6)
    before = np.linspace(0, 1, 50, endpoint=False)[1:] * t
    assert not scene.occupied(x + before * d[0, 0], y + before * d[0, 1]).any()
