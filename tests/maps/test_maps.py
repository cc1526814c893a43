"""What every method and both storages promise: one interface, one lattice."""

import math
import random

import numpy as np
import pytest

from exmor.maps import METHODS, STORAGES, GridMap, Reading, SensorModel, make_map
from exmor.maps.storage import LayerSpec, make_store

LAYERS = (LayerSpec("v", np.float64, 0.0),)

EXTENT = (-150.0, -150.0, 150.0, 150.0)


def random_readings(seed, count=30, spread=60.0):
    rng = random.Random(seed)
    return [Reading(rng.uniform(-spread, spread), rng.uniform(-spread, spread),
                    rng.uniform(-4, 4), rng.choice([math.inf, rng.uniform(3.0, 58.0)]))
            for _ in range(count)]


def test_make_map_names_what_it_allows():
    assert METHODS == ("elfes", "beckerman-oblow", "borenstein-koren", "log-odds")
    assert STORAGES == ("static", "dynamic")
    with pytest.raises(ValueError, match="elfes, beckerman-oblow, borenstein-koren, log-odds"):
        make_map("sonar")
    with pytest.raises(ValueError, match="static, dynamic"):
        make_map("elfes", storage="tiled")
    with pytest.raises(ValueError, match="extent"):
        make_map("elfes", storage="static")
    with pytest.raises(ValueError, match="extent"):
        make_map("elfes", storage="dynamic", extent=EXTENT)
    with pytest.raises(ValueError, match="x_min < x_max"):
        make_map("elfes", storage="static", extent=(10, 0, 0, 10))
    with pytest.raises(ValueError, match="cell"):
        make_map("elfes", cell=0.0)
    with pytest.raises(ValueError, match="over the budget"):
        make_map("elfes", storage="static", extent=(0, 0, 1e6, 1e6), cell=1.0)


@pytest.mark.parametrize("storage", STORAGES)
@pytest.mark.parametrize("method", METHODS)
def test_a_new_map_knows_nothing(method, storage):
    grid = make_map(method, storage=storage, extent=EXTENT if storage == "static" else None)
    assert isinstance(grid, GridMap)
    assert (grid.method, grid.storage, grid.cell, grid.updates, grid.dropped) == \
        (method, storage, 5.0, 0, 0)
    image = grid.probability_image()
    assert image.prob.size and np.all(image.prob == 0.5)
    assert not grid.known_mask().any()
    assert grid.value_image().shape == image.prob.shape == grid.known_mask().shape


@pytest.mark.parametrize("method", METHODS)
def test_nothing_seen_clears_the_cone_in_front(method):
    grid = make_map(method, cell=5.0)
    grid.update([Reading(2.5, 2.5, 0.0, math.inf)])  # the axis runs along cell centres
    image = grid.probability_image()
    xs, ys = image.centres()
    ahead = (np.abs(ys - 2.5) < 1) & (xs > 5) & (xs < 60)  # the axis out to max_range
    assert np.all(image.prob[ahead] < 0.5)
    assert np.all(image.prob[xs > 65] == 0.5)  # nothing beyond the reach
    assert np.all(image.prob[xs < -5] == 0.5)  # nor behind the sensor
    assert not np.any(image.prob > 0.5)
    assert grid.updates == 1


@pytest.mark.parametrize("method", METHODS)
def test_a_hit_marks_something_occupied_at_its_distance(method):
    grid = make_map(method)
    for _ in range(3):
        grid.update([Reading(2.5, 2.5, 0.0, 30.0)])
    image = grid.probability_image()
    xs, ys = image.centres()
    occupied = image.prob > 0.5
    assert occupied.any()
    assert np.all(np.abs(np.hypot(xs[occupied] - 2.5, ys[occupied] - 2.5) - 30.0) <= 5.0 + 3.6)
    assert np.all(image.prob[(np.abs(ys - 2.5) < 1) & (xs > 5) & (xs < 20)] < 0.5)


@pytest.mark.parametrize("method", METHODS)
def test_static_storage_drops_and_counts_what_falls_outside(method):
    extent = (0.0, 0.0, 100.0, 100.0)
    grid = make_map(method, storage="static", extent=extent)
    grid.update([Reading(500.0, 500.0, 0.0, 30.0)])  # far outside
    assert grid.dropped > 0 and not grid.known_mask().any()
    before = grid.dropped
    grid.update([Reading(87.5, 52.5, 0.0, math.inf)])  # its cone leaves the map at x = 100
    assert grid.dropped > before
    assert grid.known_mask().any()
    image = grid.probability_image()
    assert image.prob.shape == (20, 20) and (image.x0, image.y0) == (0.0, 0.0)
    inside = make_map(method, storage="static", extent=extent)
    inside.update([Reading(50.0, 50.0, 0.0, 30.0)])
    assert inside.dropped == 0


@pytest.mark.parametrize("method", METHODS)
def test_static_and_dynamic_give_the_same_map_where_both_cover(method):
    static = make_map(method, storage="static", extent=EXTENT)
    dynamic = make_map(method, storage="dynamic")
    readings = random_readings(7)
    for k in range(0, len(readings), 3):  # views of three readings
        static.update(readings[k:k + 3])
        dynamic.update(readings[k:k + 3])
    assert static.dropped == dynamic.dropped == 0
    s_img, d_img = static.probability_image(), dynamic.probability_image()
    col0 = int(round((d_img.x0 - s_img.x0) / s_img.cell))
    row0 = int(round((d_img.y0 - s_img.y0) / s_img.cell))
    ny, nx = d_img.prob.shape
    assert col0 >= 0 and row0 >= 0  # the dynamic map grew only where readings reached
    part = (slice(row0, row0 + ny), slice(col0, col0 + nx))
    assert np.array_equal(s_img.prob[part], d_img.prob)
    assert np.array_equal(static.value_image()[part], dynamic.value_image())
    assert np.array_equal(static.known_mask()[part], dynamic.known_mask())
    outside = np.ones_like(s_img.prob, dtype=bool)
    outside[part] = False
    assert np.all(s_img.prob[outside] == 0.5)


def test_dynamic_tiles_are_allocated_only_where_the_robot_went():
    grid = make_map("borenstein-koren")
    grid.update([Reading(10.0, 10.0, 0.0, 30.0)])
    tiles_near = len(grid.store.tiles)
    grid.update([Reading(10_000.0, 10_000.0, 0.0, 30.0)])
    assert len(grid.store.tiles) <= tiles_near + 4
    image = grid.probability_image()
    assert image.prob.shape[1] * image.cell > 9_900  # the image spans both places
    assert grid.known_mask().sum() == grid.known_mask()[:, :20].sum() \
        + grid.known_mask()[:, -20:].sum()


@pytest.mark.parametrize("method", METHODS)
def test_the_window_of_an_update_does_not_grow_with_the_map(method):
    small, large = make_map(method), make_map(method)
    large.store.reserve(-1000, -1000, 1000, 1000)  # 10 m x 10 m at 5 mm
    sizes = {}
    for name, grid in (("small", small), ("large", large)):
        opened = []
        real_open = grid.store.open

        def recording_open(*bounds, _real=real_open, _log=opened):
            window = _real(*bounds)
            _log.append(window.nx * window.ny)
            return window

        grid.store.open = recording_open
        grid.update(random_readings(3, count=8, spread=20.0))
        grid.flush()
        sizes[name] = opened
    assert sizes["small"] == sizes["large"] and max(sizes["small"]) < 60 * 60


@pytest.mark.parametrize("method", METHODS)
def test_cells_of_other_sizes(method):
    grid = make_map(method, cell=2.0, model=SensorModel(cone_width_deg=20.0))
    grid.update([Reading(0.0, 0.0, 0.5, 25.0)])
    assert grid.cell == 2.0 and grid.known_mask().sum() > 10
    assert grid.probability_image().cell == 2.0


def test_value_images_are_each_methods_own():
    readings = random_readings(11, count=12)
    values = {}
    for method in METHODS:
        grid = make_map(method)
        for reading in readings:
            grid.update([reading])
        values[method] = grid.value_image()
    assert values["elfes"].min() >= -1 and values["elfes"].max() <= 1
    assert values["elfes"].min() < 0 < values["elfes"].max()
    assert values["borenstein-koren"].dtype == np.uint8 and values["borenstein-koren"].max() <= 15
    assert set(np.unique(values["beckerman-oblow"])) <= {0, 1, 2, 3}
    assert values["log-odds"].min() < 0 < values["log-odds"].max()


def test_log_odds_is_clamped_and_changes_its_mind():
    grid = make_map("log-odds", storage="static", extent=EXTENT)
    hit, clear = Reading(2.5, 2.5, 0.0, 30.0), Reading(2.5, 2.5, 0.0, math.inf)
    for _ in range(50):
        grid.update([hit])
    values = grid.value_image()
    assert values.max() == pytest.approx(grid.clamp) and values.min() == pytest.approx(-grid.clamp)
    for _ in range(50):
        grid.update([clear])
    assert not (grid.probability_image().prob > 0.5).any()


@pytest.mark.parametrize("store, bounds", [
    (lambda: make_store("static", LAYERS, 5.0, (-100.0, -100.0, 100.0, 100.0)), (-5, -5, 7, 9)),
    (lambda: make_store("static", LAYERS, 5.0, (-100.0, -100.0, 100.0, 100.0)), (15, 15, 30, 30)),
    (lambda: make_store("dynamic", LAYERS, 5.0), (-5, -5, 7, 9)),  # inside one tile
    (lambda: make_store("dynamic", LAYERS, 5.0), (60, 60, 70, 70)),  # across four
])
def test_a_windows_parents_hold_its_cells_at_its_origin(store, bounds):
    """Elfes writes a window's cells through its parents, by flat index."""
    store = store()
    window = store.open(*bounds)
    parent = window.parents["v"]
    row, col = window.origin
    assert np.shares_memory(window.flat_parent("v"), parent)
    assert np.shares_memory(parent[row:row + window.ny, col:col + window.nx],
                            window.layers["v"]) or window.copied
    parent[row:row + window.ny, col:col + window.nx] = 7.0
    store.commit(window)
    ix0, iy0, ix1, iy1 = store.bounds()
    whole = store.assemble("v")
    cells = whole[window.iy0 - iy0:window.iy0 - iy0 + window.ny,
                  window.ix0 - ix0:window.ix0 - ix0 + window.nx]
    assert cells.size and np.all(cells == 7.0)
