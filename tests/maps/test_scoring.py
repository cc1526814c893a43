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
