"""A map applies the views it is given together, when it is read: the same map as one at a
time, to the last bit, and nothing a reader sees is missing."""

import copy
import math
import pickle
import random

import numpy as np
import pytest

from exmor.maps import METHODS, Reading, SensorModel, make_map
from exmor.maps.view import BATCH_ENTRIES, BATCH_SPAN

EXTENT = (-150.0, -120.0, 130.0, 140.0)  # smaller than where the robot goes: some dropped


BATCH_VIEWS = BATCH_ENTRIES // 80 // 9  # views of nine readings a batch holds at 5 mm


def robot_views(seed, count, step=4.0):
    """Views of nine readings from a robot wandering about: hits, near hits, nothing
    seen, headings of many turns; two sensors look the same way, so that one's empty
    cone covers the other's arc within a view."""
    rng = random.Random(seed)
    x = y = 0.0
    heading = rng.uniform(-10, 10)
    views = []
    for _ in range(count):
        heading += rng.uniform(-0.4, 0.4)
        x += step * math.cos(heading)
        y += step * math.sin(heading)
        if math.hypot(x, y) > 160:
            heading += math.pi
        views.append([Reading(x + 20 * math.cos(heading + a), y + 20 * math.sin(heading + a),
                              heading + a, rng.choice([math.inf, rng.uniform(0.0, 70.0),
                                                       rng.uniform(0.0, 6.0)]))
                      for a in (-1.3, -0.8, -0.3, 0.0, 0.3, 0.8, 2.9, 3.4)])
        views[-1].append(Reading(views[-1][3].x, views[-1][3].y, heading + 0.05,
                                 rng.uniform(30.0, 70.0)))
    return views


def applied_one_at_a_time(method, views, **settings):
    grid = make_map(method, **settings)
    for view in views:
        grid.update(view)
        grid.flush()
    return grid


def assert_same_map(first, second):
    assert first.dropped == second.dropped
    one, other = first.layers(), second.layers()
    assert one.keys() == other.keys()
    for name in one:
        assert np.array_equal(one[name], other[name]), name
    assert np.array_equal(first.probability_image().prob, second.probability_image().prob)
    assert first.store.bounds() == second.store.bounds()


@pytest.mark.parametrize("storage", ["dynamic", "static"])
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("seed", [1, 2])
def test_views_applied_together_give_the_map_of_one_at_a_time(method, storage, seed):
    settings = {"storage": storage, "extent": EXTENT if storage == "static" else None,
                "model": SensorModel(min_range=2.0) if seed == 2 else SensorModel()}
    views = robot_views(seed, 3 * BATCH_VIEWS + 7)
    together = make_map(method, **settings)
    for view in views:
        together.update(view)
    assert_same_map(together, applied_one_at_a_time(method, views, **settings))
    if storage == "static":
        assert together.dropped > 0  # the case of cones leaving the map was exercised


@pytest.mark.parametrize("method", METHODS)
def test_a_long_way_between_reads_is_applied_in_boxes_of_bounded_size(method):
    views = robot_views(3, BATCH_VIEWS - 1, step=40.0)  # 0.76 m in one batch of views
    grid = make_map(method)
    opened = []
    real_open = grid.store.open

    def recording_open(*bounds):
        window = real_open(*bounds)
        opened.append((window.nx, window.ny))
        return window

    grid.store.open = recording_open
    for view in views:
        grid.update(view)
    grid.flush()
    assert opened and max(max(size) for size in opened) <= BATCH_SPAN + 30
    del grid.store.open
    assert_same_map(grid, applied_one_at_a_time(method, views))


@pytest.mark.parametrize("method", METHODS)
def test_every_read_sees_every_view_given(method):
    grid = make_map(method)
    grid.update([Reading(2.5, 2.5, 0.0, 30.0)])
    assert grid.updates == 1
    assert grid.known_mask().any()  # read before any batch was full
    before = grid.probability_image().prob.copy()
    grid.update([Reading(2.5, 2.5, math.pi / 2, math.inf)])
    assert grid.value_image().shape != before.shape or \
        not np.array_equal(grid.probability_image().prob, before)
    static = make_map(method, storage="static", extent=(0.0, 0.0, 50.0, 50.0))
    static.update([Reading(500.0, 500.0, 0.0, 30.0)])
    assert static.dropped > 0  # counted when asked


@pytest.mark.parametrize("method", METHODS)
def test_a_bad_reading_is_refused_when_given_and_loses_nothing(method):
    grid = make_map(method)
    good = robot_views(4, 5)
    for view in good:
        grid.update(view)
    with pytest.raises(ValueError, match="finite"):
        grid.update([Reading(0.0, math.nan, 0.0, 10.0)])
    with pytest.raises(ValueError, match="distance"):
        grid.update([Reading(0.0, 0.0, 0.0, -3.0)])
    assert grid.updates == 5
    assert_same_map(grid, applied_one_at_a_time(method, good))


@pytest.mark.parametrize("method", METHODS)
def test_a_copy_with_views_not_yet_applied_is_the_same_map(method):
    """The replay's checkpoints copy the map sink, views not yet applied included."""
    grid = make_map(method)
    for view in robot_views(5, BATCH_VIEWS // 2):
        grid.update(view)
    for other in (copy.deepcopy(grid), pickle.loads(pickle.dumps(grid))):
        assert_same_map(other, grid)


def test_the_readings_list_may_be_reused_by_the_caller():
    grid = make_map("elfes")
    readings = [Reading(2.5, 2.5, 0.0, 30.0)]
    grid.update(readings)
    readings[0] = Reading(500.0, 500.0, 0.0, 30.0)  # the caller's next tick
    alone = make_map("elfes")
    alone.update([Reading(2.5, 2.5, 0.0, 30.0)])
    assert_same_map(grid, alone)


@pytest.mark.parametrize("method", ["elfes", "borenstein-koren"])
def test_a_reader_on_another_thread_applies_no_view_twice_and_loses_none(method):
    """A save while the loop runs reads the map, and so applies the views kept."""
    import sys
    import threading

    views = robot_views(6, 8 * BATCH_VIEWS)
    expected = applied_one_at_a_time(method, views)
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)  # switch threads as often as can be, to meet the races
    try:
        for _ in range(3):
            grid = make_map(method)
            done = threading.Event()
            errors = []

            def reader(grid=grid, done=done, errors=errors):
                try:
                    while not done.is_set():
                        grid.known_mask()
                        layers = grid.layers()
                        assert len({a.shape for a in layers.values()}) == 1  # not torn
                except Exception as error:  # a torn read, seen from the reader's side
                    errors.append(error)

            thread = threading.Thread(target=reader)
            thread.start()
            try:
                for view in views:
                    grid.update(view)
            finally:
                done.set()
                thread.join()
            assert not errors
            assert grid.updates == len(views)
            assert_same_map(grid, expected)
    finally:
        sys.setswitchinterval(interval)
