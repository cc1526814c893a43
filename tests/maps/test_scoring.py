"""Map scores: the hand-checkable case, and each score on a tiny hand-made grid."""

import json
import math

import numpy as np
import pytest

from exmor.maps import MapImage
from exmor.maps.scoring import observable_mask, score_map, truth_image


def test_the_hand_case_of_the_notes():
    p = np.array([1.0, 0.0, 0.5, 0.9])
    q = np.array([1.0, 0.0, 1.0, 0.0])
    scores = score_map(p, q, np.ones(4, dtype=bool))
    assert scores.map_score == pytest.approx(1.06)
    # Known cells 0, 1, 3 (p clipped to 0.999, 0.001, 0.9): 2 * (1 + log2 0.999) + 1 + log2 0.1
    assert scores.match == pytest.approx(2 * (1 + math.log2(0.999)) + 1 + math.log2(0.1))
    assert (scores.observable, scores.known, scores.unknown, scores.unknown_occupied) == \
        (4, 3, 1, 1)
    assert scores.precision == 0.5 and scores.recall == 1.0  # cell 3 is a false obstacle
    assert scores.coverage == pytest.approx(0.75)


# A 4 x 5 grid: the truth has a wall in row 2; the map finds it one row low in part.
TRUTH = np.array([
    [0, 0, 0, 0, 0],
    [0, 0, 0, 0, 0],
    [1, 1, 1, 1, 1],
    [0, 0, 0, 0, 0],
], dtype=bool)
PROB = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [0.9, 0.0, 0.0, 0.0, 0.0],  # an obstacle one cell below the wall
    [0.1, 0.8, 1.0, 0.5, 0.9],  # the wall: missed, found, found, unknown, found
    [0.5, 0.5, 0.5, 0.5, 0.5],  # never seen
])


def test_each_score_on_a_tiny_grid():
    observable = np.ones_like(TRUTH)
    observable[0, 0] = False  # not reached: not scored
    s = score_map(PROB, TRUTH, observable)
    # Decided cells: 19 observable - 6 at 0.5. Predicted occupied: (1,0), (2,1), (2,2), (2,4).
    assert (s.observable, s.known, s.unknown, s.undecided) == (19, 13, 6, 0)
    assert s.unknown_occupied == 1  # the wall cell at (2, 3)
    assert (s.occupied_map, s.occupied_truth) == (4, 4)  # truth among decided: (2, 0..2, 4)
    assert s.precision == pytest.approx(3 / 4)
    assert s.recall == pytest.approx(3 / 4)
    assert s.f1 == pytest.approx(0.75)
    assert s.iou == pytest.approx(3 / (3 + 1 + 1))
    # One cell of tolerance: (1, 0) sits under the wall, and the missed (2, 0) has it near.
    assert s.precision_tol == 1.0 and s.recall_tol == 1.0
    assert s.f1_tol == 1.0 and s.iou_tol == 1.0
    assert s.coverage == pytest.approx(13 / 19)
    known = observable & (PROB != 0.5)
    q = TRUTH.astype(float)
    either = observable & ((PROB != 0.5) | (q != 0.5))
    assert s.map_score == pytest.approx(np.sum((PROB[either] - q[either]) ** 2))
    p = np.clip(PROB[known], 0.001, 0.999)
    assert s.match == pytest.approx(np.sum(1 + np.log2(p * q[known] + (1 - p) * (1 - q[known]))))


def test_unknown_is_never_counted_as_free():
    truth = np.array([True, True, False])
    unseen = np.full(3, 0.5)
    s = score_map(unseen, truth, np.ones(3, dtype=bool))
    assert s.recall is None and s.precision is None and s.coverage == 0.0
    assert s.unknown_occupied == 2 and s.match == 0.0


def test_a_known_mask_counts_conflicts_as_covered_but_undecided():
    prob = np.array([0.5, 0.5, 0.0])
    known = np.array([True, False, True])
    s = score_map(prob, np.zeros(3, dtype=bool), np.ones(3, dtype=bool), known=known)
    assert (s.known, s.unknown, s.undecided) == (2, 1, 1)
    assert s.coverage == pytest.approx(2 / 3)


def test_scores_refuse_mismatched_shapes():
    with pytest.raises(ValueError, match="shape"):
        score_map(np.zeros(3), np.zeros(4), np.ones(3))


def test_to_json_is_json_and_rounded():
    s = score_map(PROB, TRUTH, np.ones_like(TRUTH))
    data = s.to_json()
    assert json.loads(json.dumps(data)) == data
    assert data["precision"] == round(s.precision, 4)
    assert data["map_score"] == round(s.map_score, 3)
    assert isinstance(data["observable"], int)
    empty = score_map(np.full(2, 0.5), np.zeros(2, bool), np.ones(2, bool)).to_json()
    assert empty["precision"] is None


def test_truth_is_rasterised_at_cell_centres_in_the_map_frame():
    image = MapImage(np.zeros((2, 3)), x0=-5.0, y0=10.0, cell=5.0)
    asked = []

    def occupied(xs, ys):
        asked.append((xs.copy(), ys.copy()))
        return xs > 0

    truth = truth_image(image, occupied)
    assert truth.tolist() == [[False, True, True], [False, True, True]]
    xs, ys = asked[0]
    assert xs[0].tolist() == [-2.5, 2.5, 7.5] and ys[:, 0].tolist() == [12.5, 17.5]
    with pytest.raises(ValueError, match="one value per cell"):
        truth_image(image, lambda xs, ys: np.zeros(3))


def test_observable_cells_lie_within_reach_of_the_path():
    image = MapImage(np.zeros((10, 20)), x0=0.0, y0=0.0, cell=10.0)  # 200 x 100 mm
    path = np.array([[20.0, 50.0], [180.0, 50.0]])
    mask = observable_mask(image, path, 25.0)
    xs, ys = image.centres()
    distance = np.where(xs < 20, np.hypot(xs - 20, ys - 50),
                        np.where(xs > 180, np.hypot(xs - 180, ys - 50), np.abs(ys - 50)))
    assert np.array_equal(mask, distance <= 25.0)
    single = observable_mask(image, np.array([[100.0, 50.0]]), 15.0)
    assert single.sum() == 4  # the four centres at 5 mm x 5 mm from the point
    assert not observable_mask(image, np.zeros((0, 2)), 50.0).any()


def _distance_to_path(image: MapImage, path: np.ndarray) -> np.ndarray:
    """Each cell centre's distance to the polyline, segment by segment (the definition)."""
    xs, ys = image.centres()
    best = np.full(xs.shape, np.inf)
    ends = zip(path[:-1], path[1:]) if len(path) > 1 else [(path[0], path[0])]
    for (ax, ay), (bx, by) in ends:
        ex, ey = bx - ax, by - ay
        length2 = ex * ex + ey * ey
        u = 0.0 if length2 == 0 else np.clip(((xs - ax) * ex + (ys - ay) * ey) / length2, 0, 1)
        best = np.minimum(best, np.hypot(xs - ax - u * ex, ys - ay - u * ey))
    return best


@pytest.mark.parametrize("seed", range(6))
def test_observable_cells_are_exactly_those_within_reach_on_any_path(seed):
    # Paths of every kind a run gives and some it rarely does: scattered points, a
    # wandering walk of short steps, points on the grid's lines, the robot standing still
    # (repeated points), vertical and horizontal steps; reaches from 0 up.
    rng = np.random.default_rng(seed)
    for trial in range(40):
        cell = float(rng.choice([1.0, 2.5, 5.0, 7.3, 10.0]))
        ny, nx = (int(n) for n in rng.integers(1, 50, size=2))
        image = MapImage(np.zeros((ny, nx)), x0=float(rng.uniform(-100, 100)),
                         y0=float(rng.uniform(-100, 100)), cell=cell)
        n = int(rng.integers(1, 25))
        kind = trial % 5
        if kind == 0:
            path = rng.uniform(-150, 350, (n, 2))
        elif kind == 1:
            path = np.cumsum(rng.normal(0, 5, (n, 2)), axis=0) + 100
        elif kind == 2:
            path = np.round(rng.uniform(-50, 300, (n, 2)) / cell) * cell
        elif kind == 3:
            path = np.repeat(rng.uniform(0, 200, (n, 2)), 3, axis=0)
        else:
            path = np.cumsum(rng.integers(-2, 3, (n, 2)) * [[cell, 0.0]], axis=0)
            path[::2, 1] += rng.uniform(-30, 30)
        reach = float(rng.choice([0.0, 5.0, 25.0, 86.0, rng.uniform(0, 100)]))
        distance = _distance_to_path(image, path)
        mask = observable_mask(image, path, reach)
        # A centre within a rounding error of the reach may fall either way.
        doubtful = np.abs(distance - reach) < 1e-9
        assert np.array_equal(mask[~doubtful], (distance <= reach)[~doubtful]), (seed, trial)


@pytest.mark.parametrize("batch", [1, 7, 50])
def test_a_path_handled_in_batches_gives_the_same_cells(monkeypatch, batch):
    # A long exploration's path is taken in batches of segments; where a batch ends must
    # not show in the cells (runs of one row from two batches overlap, for instance).
    from exmor.maps import scoring

    monkeypatch.setattr(scoring, "_BATCH_ROWS", batch)
    rng = np.random.default_rng(99)
    image = MapImage(np.zeros((40, 50)), x0=-20.0, y0=-30.0, cell=5.0)
    path = np.cumsum(rng.normal(0, 6, (120, 2)), axis=0) + [100.0, 60.0]
    distance = _distance_to_path(image, path)
    doubtful = np.abs(distance - 30.0) < 1e-9
    mask = observable_mask(image, path, 30.0)
    assert np.array_equal(mask[~doubtful], (distance <= 30.0)[~doubtful])
