"""Huge worlds stay bounded: geometry scales with the shapes, the caps refuse the rest
with a positioned message, and real processes prove the memory under a hard ceiling."""

from __future__ import annotations

import os
import resource
import select
import subprocess
import sys
import time

import numpy as np
import pytest

from exmor.geometry import Scene
from exmor.geometry.shapes import (Circle, Polygon, _segments_touch, box_polygon,
                                   polygon_is_simple)
from exmor.khepera.twin.world import (MAX_CORNERS, MAX_OBSTACLES, MAX_POLYGON_POINTS,
                                      MAX_WORLD_BYTES)
from exmor.khepera.twin.world_file import WorldError, load_world
from tests.conftest import ROOT
from tests.khepera.twin.big_worlds import (boxes_world, largest_world, polygon_world,
                                           round_points)

CEILING_MB = 512
"""Address space allowed to the processes below: an `exmor run` on the twin needs about
300 MB of it whatever the world (Python, numpy, scipy); a 5,000-box world needed 836 MB of
*resident* memory before the geometry scaled with the shapes."""


def _ceiling() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (CEILING_MB << 20, CEILING_MB << 20))


def _exmor(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-m", "exmor", *args], capture_output=True,
                          text=True, cwd=ROOT, env=env, preexec_fn=_ceiling, timeout=300)


@pytest.fixture(scope="module")
def five_thousand_boxes(tmp_path_factory):
    path = tmp_path_factory.mktemp("worlds") / "boxes5000.toml"
    path.write_text(boxes_world(5000))
    return path


def test_a_run_in_a_world_of_5000_boxes_fits_under_the_memory_ceiling(five_thousand_boxes):
    done = _exmor("run", "--world", str(five_thousand_boxes), "--max-time", "1", "--json")
    assert done.returncode == 0, done.stderr
    assert '"outcome": "time_limit"' in done.stdout


def test_the_largest_accepted_world_runs_under_the_memory_ceiling(tmp_path):
    path = tmp_path / "largest.toml"
    path.write_text(largest_world())
    world = load_world(path)
    assert len(world.obstacles) == MAX_OBSTACLES
    done = _exmor("run", "--world", str(path), "--max-time", "1", "--map", "elfes", "--json")
    assert done.returncode == 0, done.stderr
    assert '"scores": {' in done.stdout  # the map was scored against the whole world


def test_the_twin_on_a_pty_serves_a_world_of_5000_boxes_under_the_ceiling(five_thousand_boxes):
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    proc = subprocess.Popen(
        [sys.executable, "-m", "exmor", "twin", "--pty", "--no-noise", "--world",
         str(five_thousand_boxes)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        cwd=ROOT, env=env, preexec_fn=_ceiling)
    try:
        ready, _, _ = select.select([proc.stdout], [], [], 60)
        assert ready, proc.stderr.read() if proc.poll() is not None else "no device path"
        fd = os.open(proc.stdout.readline().strip(), os.O_RDWR | os.O_NOCTTY)
        try:
            os.write(fd, b"N\n")
            reply, deadline = b"", time.monotonic() + 30
            while not reply.endswith(b"\r\n") and time.monotonic() < deadline:
                if select.select([fd], [], [], 1)[0]:
                    reply += os.read(fd, 256)
            assert reply.startswith(b"n,") and len(reply.split(b",")) == 9
        finally:
            os.close(fd)
        assert proc.poll() is None, proc.stderr.read()
    finally:
        proc.kill()
        proc.wait()


def _write(tmp_path, text: str):
    path = tmp_path / "big.toml"
    path.write_text(text)
    return path


def _line_of(text: str, line_text: str, occurrence: int) -> int:
    """1-based number of the line that is `line_text` for the occurrence-th time (from 0)."""
    found = [k for k, line in enumerate(text.splitlines(), start=1) if line == line_text]
    return found[occurrence]


def test_one_obstacle_more_than_the_cap_is_refused_at_its_table(tmp_path):
    text = boxes_world(MAX_OBSTACLES + 1)
    path = _write(tmp_path, text)
    line = _line_of(text, "[[obstacle]]", MAX_OBSTACLES)
    with pytest.raises(WorldError) as caught:
        load_world(path)
    assert str(caught.value) == (
        f"{path}:{line}:3: obstacle[{MAX_OBSTACLES}]: a world holds at most {MAX_OBSTACLES} "
        f"obstacles; this one has {MAX_OBSTACLES + 1}")


@pytest.mark.parametrize("count", [MAX_POLYGON_POINTS + 1, 100_000])
def test_a_polygon_of_too_many_points_is_refused_before_any_check(tmp_path, count):
    path = _write(tmp_path, polygon_world(count))
    with pytest.raises(WorldError) as caught:
        load_world(path)
    assert str(caught.value) == (f"{path}:7:10: obstacle[0].points: {count} points; a polygon "
                                 f"has at most {MAX_POLYGON_POINTS} (split a larger outline "
                                 "into several)")


def test_a_file_too_large_for_a_world_is_refused_unread(tmp_path):
    path = _write(tmp_path, "width = 600\nheight = 450\n" + "# padding\n" * 500_000)
    assert path.stat().st_size > MAX_WORLD_BYTES
    with pytest.raises(WorldError) as caught:
        load_world(path)
    assert str(caught.value) == (
        f"{path}: 5.0 MB is too large for a world file; expected at most "
        f"{MAX_WORLD_BYTES / 1e6:g} MB (a world holds at most {MAX_OBSTACLES} obstacles and "
        f"{MAX_CORNERS} corners)")


def test_the_corners_of_all_obstacles_are_capped_at_the_one_that_passes(tmp_path):
    polygon = ", ".join(f"[{x:g}, {y:g}]" for x, y in round_points(MAX_POLYGON_POINTS, 500,
                                                                     500, 300))
    table = f'[[obstacle]]\nshape = "polygon"\npoints = [{polygon}]\n'
    count = MAX_CORNERS // MAX_POLYGON_POINTS + 1
    text = "width = 1000\nheight = 1000\nstart = { x = 950, y = 950 }\n" + table * count
    path = _write(tmp_path, text)
    with pytest.raises(WorldError) as caught:
        load_world(path)
    last = count - 1
    line = _line_of(text, "[[obstacle]]", last) + 2
    assert str(caught.value) == (
        f"{path}:{line}:10: obstacle[{last}].points: the obstacles up to this one "
        f"have {count * MAX_POLYGON_POINTS} corners in all; a world holds at most "
        f"{MAX_CORNERS} (a box or a wall has 4, a polygon its points)")


@pytest.mark.parametrize("count", [1000, 3000])
def test_polygons_of_thousands_of_points_are_read_with_the_usual_verdicts(tmp_path, count):
    points = round_points(count, 1000, 1000, 400)
    assert load_world(_write(tmp_path, polygon_world(count))).obstacles[0].params["points"]
    crossed = points[:]
    crossed[10], crossed[count // 2] = crossed[count // 2], crossed[10]  # two far corners swap
    text = polygon_world(count).split("points = ")[0] + "points = [" + ", ".join(
        f"[{x:g}, {y:g}]" for x, y in crossed) + "]\n"
    with pytest.raises(WorldError, match=r":7:10: obstacle\[0\]\.points: edges cross or touch; "
                                         r"expected a simple polygon"):
        load_world(_write(tmp_path, text))


def _pairwise_simple(points) -> bool:
    """The definition: no two non-adjacent edges touch, every pair tested."""
    p = np.asarray(points, dtype=float)
    n = len(p)
    i, j = np.triu_indices(n, k=2)
    keep = ~((i == 0) & (j == n - 1))
    i, j = i[keep], j[keep]
    b = np.roll(p, -1, axis=0)
    return not _segments_touch(p[i], b[i], p[j], b[j]).any()


def test_the_pruned_self_crossing_check_agrees_with_every_pair_tested():
    rng = np.random.default_rng(15)
    verdicts = set()
    for trial in range(600):
        n = int(rng.integers(3, 40))
        if trial % 3 == 0:  # on a coarse lattice: collinear overlaps and shared corners
            points = rng.integers(0, 5, (n, 2)).astype(float)
        elif trial % 3 == 1:
            points = rng.uniform(0, 100, (n, 2))
        else:  # star-shaped, so often simple; sometimes a corner repeated
            angles = np.sort(rng.uniform(0, 2 * np.pi, n))
            radii = rng.uniform(10, 50, n)
            points = np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])
            if trial % 2:
                points[rng.integers(n)] = points[rng.integers(n)]
        expected = _pairwise_simple(points)
        assert polygon_is_simple([tuple(p) for p in points]) == expected, points.tolist()
        verdicts.add(expected)
    assert verdicts == {True, False}


def _crowded_scene() -> tuple[list, Scene]:
    rng = np.random.default_rng(7)
    shapes = []
    for k in range(120):
        x, y = rng.uniform(0, 900), rng.uniform(0, 600)
        if k % 3 == 0:
            shapes.append(box_polygon(x, y, rng.uniform(5, 60), rng.uniform(5, 60)))
        elif k % 3 == 1:
            shapes.append(Circle(x, y, rng.uniform(3, 30)))
        else:
            shapes.append(Polygon(tuple(round_points(int(rng.integers(3, 30)), x, y,
                                                     rng.uniform(5, 40)))))
    return shapes, Scene(shapes, arena=(900, 600))


def test_culled_queries_answer_as_each_shape_alone_would():
    shapes, scene = _crowded_scene()
    gx, gy = np.meshgrid(np.arange(-10, 910, 7.0), np.arange(-10, 610, 7.0))
    alone = [Scene([s]) for s in shapes]
    inside = np.any([one.occupied(gx, gy) for one in alone], axis=0)
    outside = (gx < 0) | (gx > 900) | (gy < 0) | (gy > 600)
    assert np.array_equal(scene.occupied(gx, gy), inside | outside)
    xs, ys = gx.ravel()[::13], gy.ravel()[::13]
    nearest = np.min([one.clearance(xs, ys)[0] for one in alone], axis=0)
    assert np.array_equal(Scene(shapes).clearance(xs, ys)[0], nearest)
    for x, y in zip(xs[::50], ys[::50]):
        near = scene.near(x, y, 80.0)
        expect = [k for k, one in enumerate(alone)
                  if one.occupied(np.array([x]), np.array([y]))[0]
                  or one.outline_distance(np.array([x]), np.array([y]))[0] <= 80.0]
        assert list(near.ids) == expect
