"""The cone and axis cells: the templates never miss a cell of the exact cone."""

import math
from functools import lru_cache

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from exmor.maps import SensorModel
from exmor.maps.cone import Cones
from exmor.maps.storage import DynamicStore, LayerSpec

LAYER = (LayerSpec("v", np.float64, 0.0),)


def brute_force_cone(x, y, direction, distance, model, cell):
    """Every cell centre in the cone, by testing the whole disc of the reach."""
    reach = distance + model.range_error if distance <= model.max_range else model.max_range
    n = math.ceil((reach + cell) / cell) + 2
    ci, cj = np.meshgrid(np.arange(-n, n + 1) + math.floor(x / cell),
                         np.arange(-n, n + 1) + math.floor(y / cell))
    dx, dy = (ci + 0.5) * cell - x, (cj + 0.5) * cell - y
    delta = np.hypot(dx, dy)
    off = np.abs(np.angle(np.exp(1j * (np.arctan2(dy, dx) - direction))))
    inside = (delta <= reach) & (delta >= model.min_range) & (off <= model.cone_width / 2)
    inside &= delta > 1e-9  # the sensor's own centre has no direction
    return set(zip(ci[inside].tolist(), cj[inside].tolist()))


@lru_cache(maxsize=None)
def cones_for(width: float, cell: float) -> tuple[SensorModel, Cones]:
    """One model and its templates per width and cell size: building the templates is
    what costs, and a Cones object keeps nothing of the readings it placed."""
    model = SensorModel(cone_width_deg=width)
    return model, Cones(model, cell)


def cells_of(cones, store, reading):
    view = cones.view([[reading]])
    window = store.open(*view.bounds)
    found = cones.cone_cells(view, window)
    return {(c + window.ix0, r + window.iy0) for c, r in zip(found.col.tolist(),
                                                            found.row.tolist())}, found


@settings(max_examples=150, deadline=None)
@given(x=st.floats(-500, 500), y=st.floats(-500, 500), direction=st.floats(-10, 10),
       distance=st.one_of(st.floats(0, 70), st.just(math.inf)),
       cell=st.sampled_from([2.0, 5.0, 7.5]), width=st.sampled_from([10.0, 30.0, 60.0]))
@example(x=1.0, y=1.0, direction=-2.0, distance=math.inf, cell=2.0, width=10.0)  # on a centre
def test_templates_find_exactly_the_cone(x, y, direction, distance, cell, width):
    model, cones = cones_for(width, cell)
    store = DynamicStore(LAYER, cell)
    found, cells = cells_of(cones, store, (x, y, direction, distance))
    expected = brute_force_cone(x, y, direction, distance, model, cell)
    # The exact test at a centre sitting on the sensor itself may go either way.
    found.discard((math.floor(x / cell), math.floor(y / cell)))
    expected.discard((math.floor(x / cell), math.floor(y / cell)))
    assert found == expected
    assert np.all(np.abs(cells.theta) <= model.cone_width / 2 + 1e-9)


def test_a_short_reading_covers_fewer_cells_than_nothing_seen():
    cones = Cones(SensorModel(), 5.0)
    store = DynamicStore(LAYER, 5.0)
    near, _ = cells_of(cones, store, (0.0, 0.0, 0.0, 10.0))
    clear, _ = cells_of(cones, store, (0.0, 0.0, 0.0, math.inf))
    beyond, _ = cells_of(cones, store, (0.0, 0.0, 0.0, 61.0))
    assert near < clear and beyond == clear


def test_ray_cells_run_along_the_axis_to_the_hit():
    cones = Cones(SensorModel(), 5.0)
    store = DynamicStore(LAYER, 5.0)
    view = cones.view([[(2.5, 2.5, 0.0, 30.0), (2.5, 2.5, math.pi / 2, math.inf)]])
    window = store.open(*view.bounds)
    ray = cones.ray_cells(view, window)
    line0 = sorted(c + window.ix0 for c, k in zip(ray.line_col, ray.line_reading) if k == 0)
    assert line0 == [0, 1, 2, 3, 4, 5]  # x 2.5 .. 30: cells 0..5, the hit cell 6 excluded
    assert list(ray.hit_reading) == [0]
    assert (ray.hit_col[0] + window.ix0, ray.hit_row[0] + window.iy0) == (6, 0)
    rows1 = sorted(r + window.iy0 for r, k in zip(ray.line_row, ray.line_reading) if k == 1)
    assert rows1 == list(range(0, 13))  # nothing seen: out to 60 mm, no hit


def test_maps_of_one_model_and_cell_share_their_templates_and_cannot_spoil_them():
    import copy

    from exmor.maps import make_map

    first, second = make_map("elfes"), make_map("log-odds")
    assert first.cones is second.cones  # built once: some 17 ms
    assert copy.deepcopy(first).cones is first.cones
    assert make_map("elfes", cell=2.0).cones is not first.cones
    with pytest.raises(ValueError, match="read-only"):
        first.cones.vectors[0, 0, 0] = 0.0
