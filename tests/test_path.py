"""Paths with bounded memory: thinned by distance, halved when they grow too long."""

from __future__ import annotations

import math

import pytest

from exmor.path import ThinnedPath


def test_a_point_is_kept_each_time_the_position_moved_the_step():
    path = ThinnedPath(2.0)
    kept = [path.add(x * 0.5, 0.0) for x in range(9)]
    assert path == [(0.0, 0.0), (2.0, 0.0), (4.0, 0.0)]
    assert kept.count(True) == 3 and kept[0] is True


def test_a_long_run_never_holds_more_than_the_limit_and_keeps_its_ends():
    path = ThinnedPath(1.0, limit=100)
    for k in range(10_000):
        path.add(float(k), 0.0)
    assert len(path) <= 101
    assert path[0] == (0.0, 0.0) and path[-1][0] >= 9999.0 - path.step  # within a step
    assert path.halvings >= 6 and path.step == 2.0 ** path.halvings
    gaps = [b[0] - a[0] for a, b in zip(path, path[1:])]
    assert max(gaps) <= 2 * path.step  # the shape is kept within the current step


def test_a_circle_stays_a_circle_after_halving():
    path = ThinnedPath(1.0, limit=64)
    for k in range(5000):
        a = k / 5000 * 2 * math.pi
        path.add(100 * math.cos(a), 100 * math.sin(a))
    assert len(path) <= 65
    assert all(abs(math.hypot(x, y) - 100) < 1e-9 for x, y in path)


@pytest.mark.parametrize(("step", "limit"), [(0, 10), (-1, 10), (math.inf, 10), (1, 3)])
def test_bad_settings_are_refused(step, limit):
    with pytest.raises(ValueError):
        ThinnedPath(step, limit)
