"""A RayFan (rays fixed to a moving body) answers what Scene.cast_rays answers for the same
rays placed in the world, whatever the pose, and the clearance grid bounds the clearance
from below: the IR model and the motion rest on both."""

from __future__ import annotations

import math

import numpy as np
import pytest

from exmor.geometry import Circle, Polygon, Scene, box_polygon, from_frame, rotate
from exmor.geometry.ray_fan import RayFan

ROOM = Scene([box_polygon(200, 150, 120, 80), Circle(600, 300, 45),
              Polygon(((350, 450), (450, 520), (300, 560))), Circle(150, 500, 20)],
             arena=(800, 650))


def fan_rays(seed: int, count: int = 40):
    rng = np.random.default_rng(seed)
    angles = rng.uniform(-math.pi, math.pi, count)
    return (rng.uniform(-30, 30, count), rng.uniform(-30, 30, count),
            np.cos(angles), np.sin(angles))


def world_cast(scene, rays, pose):
    ox, oy, dx, dy = rays
    wx, wy = from_frame(ox[:, None], oy[:, None], pose)
    vx, vy = rotate(dx[:, None], dy[:, None], pose[2])
    return scene.cast_rays_xy(wx, wy, vx, vy)


@pytest.mark.parametrize("seed", range(4))
def test_a_fan_sees_what_the_scene_sees_at_every_pose(seed):
    rays = fan_rays(seed)
    fan = RayFan(*rays)
    rng = np.random.default_rng(100 + seed)
    hits = 0
    for _ in range(200):
        pose = (rng.uniform(-50, 850), rng.uniform(-50, 700), rng.uniform(-7, 7))
        want, got = world_cast(ROOM, rays, pose), fan.cast(ROOM, pose)
        seen = np.isfinite(want.distance)
        assert np.array_equal(np.isfinite(got.distance), seen)
        assert got.distance[seen] == pytest.approx(want.distance[seen], abs=1e-9)
        assert got.cosine == pytest.approx(want.cosine, abs=1e-9)
        # Where two shapes meet at the hit point either index is right.
        other = got.index != want.index
        assert got.distance[other] == pytest.approx(want.distance[other], abs=1e-9)
        assert other.sum() <= 2
        hits += int(seen.sum())
    assert hits > 1000  # the poses really put shapes in front of the rays


def test_weighted_casts_carry_the_shapes_weight_times_the_cosine():
    rays = fan_rays(7)
    weights = np.array([0.9, 0.5, 0.3, 0.7, 0.2])  # four shapes, then the arena
    fan = RayFan(*rays, weights=weights)
    pose = (420.0, 330.0, 0.4)
    hits = fan.cast(ROOM, pose)
    distance, surface = fan.cast_weighted(ROOM, pose)
    seen = np.isfinite(hits.distance)
    assert seen.all()  # inside a closed arena every ray ends somewhere
    assert distance == pytest.approx(hits.distance)
    assert surface == pytest.approx(hits.cosine * weights[hits.index])


def test_a_ray_along_an_edge_is_no_hit_on_it():
    # Straight along the bottom face of a box, from outside its corner: the scene sees the
    # arena wall beyond, never a hit at the ray's start on the edge's line.
    scene = Scene([box_polygon(100, 0, 50, 50)], arena=(400, 300))
    fan = RayFan(np.zeros(1), np.zeros(1), np.ones(1), np.zeros(1))
    got = fan.cast(scene, (20.0, 0.0, 0.0))
    assert got.distance[0] == pytest.approx(80.0)  # the box's corner, head on its left face
    assert got.index[0] == 0


def test_an_empty_scene_and_a_new_scene_each_answer_for_themselves():
    fan = RayFan(*fan_rays(3))
    empty = Scene([])
    nothing = fan.cast(empty, (0.0, 0.0, 0.0))
    assert np.isinf(nothing.distance).all() and (nothing.index == -1).all()
    distance, _ = fan.cast_weighted(empty, (0.0, 0.0, 0.0))
    assert np.isinf(distance).all()
    # the fan keeps one scene's table: a switch back and forth must not mix them
    boxed = Scene([], arena=(100, 100))
    pose = (50.0, 50.0, 1.0)
    assert np.isfinite(fan.cast(boxed, pose).distance).all()
    assert np.isinf(fan.cast(empty, pose).distance).all()
    assert fan.cast(boxed, pose).distance == pytest.approx(
        world_cast(boxed, fan_rays(3), pose).distance)


def test_the_clearance_grid_never_promises_more_room_than_there_is():
    from exmor.geometry.clearance_grid import CELL_MM, ClearanceGrid

    grid = ClearanceGrid(ROOM)
    rng = np.random.default_rng(11)
    xs, ys = rng.uniform(-40, 840, 3000), rng.uniform(-40, 690, 3000)
    truth, _ = ROOM.clearance(xs, ys)
    floors = np.array([grid.floor(x, y) for x, y in zip(xs, ys)])
    assert (floors <= truth).all()
    # and it is a useful bound: never more than a cell's diagonal below the truth
    assert (truth - floors <= CELL_MM * math.sqrt(2) + 1e-6).all()
    assert (floors > 50).sum() > 500  # open floor is seen as open


def test_a_fan_in_a_scene_of_circles_alone_or_edges_alone():
    rays = fan_rays(5)
    fan = RayFan(*rays)
    rng = np.random.default_rng(21)
    for scene in (Scene([Circle(300, 300, 60), Circle(420, 260, 25)]),
                  Scene([box_polygon(250, 250, 90, 40)])):
        for _ in range(50):
            pose = (rng.uniform(150, 500), rng.uniform(150, 450), rng.uniform(-4, 4))
            want, got = world_cast(scene, rays, pose), fan.cast(scene, pose)
            seen = np.isfinite(want.distance)
            assert np.array_equal(np.isfinite(got.distance), seen)
            assert got.distance[seen] == pytest.approx(want.distance[seen], abs=1e-9)
            assert got.cosine == pytest.approx(want.cosine, abs=1e-9)
