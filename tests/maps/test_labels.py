"""Beckerman & Oblow: the label lattice, order independence, and each relabelling rule."""

import math
import random

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from exmor.maps import Reading, make_map
from exmor.maps.labels import CONFLICT, EMPTY, OCCUPIED, UNKNOWN, join, relabel

labels = st.sampled_from([UNKNOWN, EMPTY, OCCUPIED, CONFLICT])


@given(labels, labels)
def test_join_is_commutative(a, b):
    assert join(a, b) == join(b, a)


@given(labels, labels, labels)
def test_join_is_associative(a, b, c):
    assert join(join(a, b), c) == join(a, join(b, c))


@given(labels)
def test_join_is_idempotent_with_unknown_as_bottom_and_conflict_as_top(a):
    assert join(a, a) == a
    assert join(a, UNKNOWN) == a
    assert join(a, CONFLICT) == CONFLICT


def test_empty_joined_with_occupied_is_conflict():
    assert join(EMPTY, OCCUPIED) == CONFLICT
    assert join(np.array([EMPTY, UNKNOWN]), np.array([OCCUPIED, EMPTY])).tolist() == \
        [CONFLICT, EMPTY]


def scattered_readings(seed):
    rng = random.Random(seed)
    readings = []
    for _ in range(40):
        distance = rng.choice([math.inf, rng.uniform(5.0, 60.0)])
        readings.append(Reading(rng.uniform(-30, 30), rng.uniform(-30, 30),
                                rng.uniform(-math.pi, math.pi), distance))
    return readings


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_map_does_not_depend_on_the_order_of_the_readings(seed):
    readings = scattered_readings(seed)
    shuffled = readings[:]
    random.Random(seed + 100).shuffle(shuffled)
    maps = []
    for order in (readings, shuffled):
        grid = make_map("beckerman-oblow", storage="static", extent=(-120, -120, 120, 120))
        for reading in order:
            grid.update([reading])
        maps.append(grid)
    one_view = make_map("beckerman-oblow", storage="static", extent=(-120, -120, 120, 120))
    one_view.update(readings)
    first = maps[0]
    resolved = first.value_image()
    assert (resolved == CONFLICT).any() or (resolved == OCCUPIED).any()
    for other in (maps[1], one_view):
        assert np.array_equal(other.value_image(), resolved)
        for name, layer in first.layers().items():
            assert np.array_equal(other.layers()[name], layer), name


def test_counts_and_nearest_sightings_are_kept():
    grid = make_map("beckerman-oblow", storage="static", extent=(-50, -50, 50, 50))
    grid.update([Reading(2.5, 2.5, 0.0, 30.0)])
    grid.update([Reading(2.5, 2.5, 0.0, 30.0)])
    layers = grid.layers()
    arc = layers["label"] == OCCUPIED
    assert arc.any() and np.all(layers["seen_occupied"][arc] == 2)
    assert np.all(layers["seen_empty"][layers["label"] == EMPTY] == 2)
    assert np.all(np.abs(layers["near_occupied"][arc] - 30.0) <= 5.0)
    assert grid.arc_count == 1  # the same arc twice is kept once


# --- the relabelling rules on hand-built cells ---------------------------------------

def test_rule_1_overhang_seen_empty_from_nearer_becomes_empty():
    lab = np.array([[CONFLICT, CONFLICT]], dtype=np.uint8)
    near_empty = np.array([[10.0, 50.0]])
    near_occupied = np.array([[30.0, 30.0]])
    assert relabel(lab, near_empty, near_occupied, []).tolist() == [[EMPTY, CONFLICT]]


def test_rule_3_the_rest_of_a_partly_emptied_arc_becomes_occupied():
    lab = np.array([[CONFLICT, CONFLICT, OCCUPIED]], dtype=np.uint8)
    near_empty = np.array([[10.0, 50.0, np.inf]])
    near_occupied = np.array([[30.0, 30.0, 30.0]])
    arcs = [np.array([0, 1, 2])]
    assert relabel(lab, near_empty, near_occupied, arcs).tolist() == \
        [[EMPTY, OCCUPIED, OCCUPIED]]


def test_rule_2_an_arc_is_never_emptied_entirely():
    lab = np.array([[CONFLICT, CONFLICT, CONFLICT]], dtype=np.uint8)
    near_empty = np.array([[10.0, 20.0, 15.0]])
    near_occupied = np.array([[30.0, 30.0, 30.0]])
    arcs = [np.array([0, 1, 2])]
    # The cell seen empty from the farthest keeps the reflector, unresolved.
    assert relabel(lab, near_empty, near_occupied, arcs).tolist() == \
        [[EMPTY, CONFLICT, EMPTY]]


def test_rule_4_what_no_rule_resolves_stays_conflict():
    lab = np.array([[CONFLICT, CONFLICT, EMPTY, UNKNOWN]], dtype=np.uint8)
    near_empty = np.array([[40.0, 40.0, 5.0, np.inf]])
    near_occupied = np.array([[30.0, 30.0, np.inf, np.inf]])
    arcs = [np.array([0, 1])]  # nothing of this arc was emptied
    assert relabel(lab, near_empty, near_occupied, arcs).tolist() == \
        [[CONFLICT, CONFLICT, EMPTY, UNKNOWN]]


def test_rules_do_not_depend_on_the_order_of_the_arcs():
    rng = np.random.default_rng(5)
    lab = rng.choice([EMPTY, OCCUPIED, CONFLICT], size=(6, 6)).astype(np.uint8)
    near_empty = np.where(lab & EMPTY, rng.uniform(5, 60, (6, 6)), np.inf)
    near_occupied = np.where(lab & OCCUPIED, rng.uniform(5, 60, (6, 6)), np.inf)
    occupied_cells = np.flatnonzero(lab.ravel() & OCCUPIED)
    arcs = [rng.choice(occupied_cells, size=4, replace=False) for _ in range(12)]
    first = relabel(lab, near_empty, near_occupied, arcs)
    assert not np.array_equal(first, lab)  # the case exercises the rules
    for _ in range(5):
        order = rng.permutation(len(arcs))
        assert np.array_equal(relabel(lab, near_empty, near_occupied,
                                      [arcs[i] for i in order]), first)


# --- the same rules reached through readings -----------------------------------------

EXTENT = (-60.0, -80.0, 100.0, 60.0)


def test_a_wide_arc_overhanging_empty_space_is_cut_back():
    grid = make_map("beckerman-oblow", storage="static", extent=EXTENT)
    grid.update([Reading(0.0, 0.0, 0.0, 40.0)])  # its arc: x 35..45, y -10..10
    arc = grid.raw_label_image() == OCCUPIED
    grid.update([Reading(40.0, -5.0, math.pi / 2, math.inf)])  # nearby, clears the top
    grid.update([Reading(40.0, -60.0, math.pi / 2, math.inf)])  # far off, clears the foot
    raw, resolved = grid.raw_label_image(), grid.value_image()
    layers = grid.layers()
    conflict = arc & (raw == CONFLICT)
    nearer = layers["near_empty"] < layers["near_occupied"]
    assert (conflict & nearer).any() and (conflict & ~nearer).any()
    assert np.all(resolved[conflict & nearer] == EMPTY)  # rule 1
    assert np.all(resolved[conflict & ~nearer] == OCCUPIED)  # rule 3
    assert np.all(resolved[arc & (raw == OCCUPIED)] == OCCUPIED)


def test_an_arc_seen_empty_everywhere_from_nearby_keeps_one_conflict_cell():
    grid = make_map("beckerman-oblow", storage="static", extent=EXTENT)
    grid.update([Reading(0.0, 0.0, 0.0, 40.0)])  # an echo that came back too long
    arc = grid.raw_label_image() == OCCUPIED
    for y in np.arange(-20.0, 20.5, 2.5):
        grid.update([Reading(22.5, float(y), 0.0, math.inf)])  # clear, from close by
    resolved = grid.value_image()
    assert np.all(grid.raw_label_image()[arc] == CONFLICT)
    assert not (resolved == OCCUPIED).any()
    kept = arc & (resolved == CONFLICT)
    assert kept.any()
    near_empty = grid.layers()["near_empty"]
    assert np.all(near_empty[kept] == near_empty[arc].max())


def test_label_probability_view():
    grid = make_map("beckerman-oblow", storage="static", extent=EXTENT)
    grid.update([Reading(0.0, 0.0, 0.0, 40.0)])
    grid.update([Reading(40.0, -5.0, math.pi / 2, math.inf)])
    grid.update([Reading(40.0, -60.0, math.pi / 2, math.inf)])
    resolved, prob = grid.value_image(), grid.probability_image().prob
    assert np.all(prob[resolved == EMPTY] == 0.0)
    assert np.all(prob[resolved == OCCUPIED] == 1.0)
    assert np.all(prob[(resolved == UNKNOWN) | (resolved == CONFLICT)] == 0.5)
    assert np.array_equal(grid.known_mask(), resolved != UNKNOWN)
