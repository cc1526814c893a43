"""The seeded room generator: the properties every generated room promises."""

from __future__ import annotations

import subprocess
import sys

import pytest

from exmor.geometry import box_polygon
from exmor.khepera.twin.rooms import (SHAPES, SURFACES, RoomSpec, generate_room,
                                      narrowest_passage, shape_gap)
from exmor.khepera.twin.world import LIGHT_CONDITIONS
from exmor.khepera.twin.world_file import parse_world
from tests.conftest import ROOT

SEEDS = range(60)


def test_the_same_seed_makes_the_same_room_and_others_differ():
    assert generate_room(7) == generate_room(7)
    assert len({generate_room(seed) for seed in range(10)}) == 10


@pytest.mark.parametrize("seed", SEEDS)
def test_every_room_keeps_its_sizes_passages_and_a_clear_start(seed):
    room = generate_room(seed)
    assert 500 <= room.width <= 1000 and 400 <= room.height <= 800
    assert 0 <= len(room.obstacles) <= 4
    assert narrowest_passage(room) >= 110.0 - 1.0  # outline sampled every 2 mm
    x, y, heading = room.start
    clearance = room.geometry.clearance(x, y)[0][0]
    assert clearance >= 27.5 + 20.0  # the body clears everything by the margin
    assert 0 <= heading < 360
    assert parse_world(room.to_toml()) == room  # a world file like any other


def test_over_seeds_every_shape_surface_light_and_count_appears():
    rooms = [generate_room(seed) for seed in SEEDS]
    assert {o.shape for r in rooms for o in r.obstacles} == set(SHAPES)
    assert {o.reflectance for r in rooms for o in r.obstacles} == set(SURFACES.values())
    assert {r.light for r in rooms} == set(LIGHT_CONDITIONS)
    assert {len(r.obstacles) for r in rooms} == {0, 1, 2, 3, 4}
    headings = [r.start[2] for r in rooms]
    assert min(headings) < 90 and max(headings) > 270  # the start faces every way


def test_a_wider_passage_asked_for_is_kept():
    spec = RoomSpec(min_passage=200.0)
    for seed in range(20):
        assert narrowest_passage(generate_room(seed, spec)) >= 199.0


def test_the_gap_between_two_shapes_is_measured_edge_to_edge():
    a, b = box_polygon(0, 0, 100, 100), box_polygon(150, 30, 50, 50)
    assert shape_gap(a, b) == pytest.approx(50.0, abs=1e-9)
    assert shape_gap(a, box_polygon(50, 50, 10, 10)) == 0.0  # one inside the other


def test_a_bad_spec_is_refused_with_the_reason():
    with pytest.raises(ValueError, match="width range"):
        RoomSpec(width=(800.0, 500.0))


def test_the_module_writes_a_room_as_a_world_file():
    out = subprocess.run([sys.executable, "-m", "exmor.khepera.twin.rooms", "7"],
                         capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.returncode == 0, out.stderr
    assert parse_world(out.stdout) == generate_room(7)
    bad = subprocess.run([sys.executable, "-m", "exmor.khepera.twin.rooms", "seven"],
                         capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert bad.returncode == 2 and "usage" in bad.stderr
