"""How good a map is, against the ground truth rasterised onto the map's own grid.

Only observable cells are scored (within reach of the true path), and a cell the map does
not know (probability exactly 0.5, or outside `known` when given) is counted apart, never
as free: a map is not punished for what it could not have seen, and coverage says how much
that was. The occupied class is cut at 0.5 (above = occupied, below = free).

- precision, recall, F1, IoU of the occupied class, exactly and with one cell of
  tolerance (a predicted obstacle counts if the truth has one within the 3 x 3 around it,
  and a true obstacle is found if the map has one there; walls are often one cell off);
- coverage = known observable cells / observable cells;
- map score = sum of (p - q)^2 over observable cells where either is not 0.5 (0 is
  perfect);
- Martin-Moravec match = sum of 1 + log2(p q + (1-p)(1-q)) over known observable cells,
  p clipped to [0.001, 0.999]: bits, +1 per perfectly agreeing cell.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Callable, Protocol

import numpy as np

THRESHOLD = 0.5
MATCH_CLIP = 0.001


class GridLike(Protocol):
    """Anything with a grid like `MapImage`'s: a (ny, nx) `prob`, x0, y0 and cell (mm)."""

    prob: np.ndarray
    x0: float
    y0: float
    cell: float


def _centres(grid: GridLike) -> tuple[np.ndarray, np.ndarray]:
    ny, nx = np.shape(grid.prob)
    xs = grid.x0 + (np.arange(nx) + 0.5) * grid.cell
    ys = grid.y0 + (np.arange(ny) + 0.5) * grid.cell
    return np.meshgrid(xs, ys)


def truth_image(grid: GridLike,
                occupied: Callable[[np.ndarray, np.ndarray], np.ndarray]) -> np.ndarray:
    """The ground truth on `grid`: `occupied(xs, ys)` asked at every cell centre, in the
    MAP frame (the caller's callable turns map coordinates into the world's)."""
    xs, ys = _centres(grid)
    truth = np.asarray(occupied(xs, ys), dtype=bool)
    if truth.shape != xs.shape:
        raise ValueError(f"occupied(xs, ys) must answer one value per cell centre, shape "
                         f"{xs.shape}, got {truth.shape}")
    return truth


def observable_mask(grid: GridLike, path_xy: np.ndarray, reach_mm: float) -> np.ndarray:
    """The cells whose centres lie within `reach_mm` of the true path (a polyline of
    (n, 2) points in the map frame).

    The cells near one segment form a capsule: a disc round each end and the band between.
    Along a row of cell centres that is one run of cells, whose ends follow from the
    row's height in closed form; so the work grows with segments x rows, not with
    segments x cells, and the runs are filled at once, each as +1 where it starts and -1
    after it ends, summed along the rows."""
    if not (math.isfinite(reach_mm) and reach_mm >= 0):
        raise ValueError(f"the reach must be a number of mm >= 0, got {reach_mm}")
    ny, nx = np.shape(grid.prob)
    mask = np.zeros((ny, nx), dtype=bool)
    path = np.asarray(path_xy, dtype=float).reshape(-1, 2)
    if not len(path) or not mask.size:
        return mask
    a = path[:-1] if len(path) > 1 else path
    b = path[1:] if len(path) > 1 else path
    cell, reach = grid.cell, float(reach_mm)
    # Per segment, the rows of centres its capsule can reach.
    low = np.minimum(a[:, 1], b[:, 1]) - reach - grid.y0
    high = np.maximum(a[:, 1], b[:, 1]) + reach - grid.y0
    first = np.maximum(np.ceil(low / cell - 0.5), 0).astype(np.int64)
    last = np.minimum(np.floor(high / cell - 0.5), ny - 1).astype(np.int64)
    counts = np.maximum(last - first + 1, 0)
    # Segments in batches of about _BATCH_ROWS (segment, row) entries, so that a long
    # exploration's path never needs arrays of millions of entries at once.
    ends = np.cumsum(counts)
    cuts = np.searchsorted(ends, np.arange(_BATCH_ROWS, int(ends[-1]), _BATCH_ROWS))
    for k in np.split(np.arange(len(a)), np.unique(cuts) + 1):
        if k.size and counts[k].sum():
            _mark_runs(mask, grid, a[k], b[k], first[k], counts[k], reach)
    return mask


_BATCH_ROWS = 200_000
"""(segment, row) entries handled at once by `observable_mask`."""


def _mark_runs(mask: np.ndarray, grid: GridLike, a: np.ndarray, b: np.ndarray,
               first: np.ndarray, counts: np.ndarray, reach: float) -> None:
    """Mark the cells within `reach` of the segments a -> b, whose capsules reach
    `counts` rows of centres from row `first` on."""
    ny, nx = mask.shape
    cell = grid.cell
    total = int(counts.sum())
    seg = np.repeat(np.arange(len(a)), counts)
    row = first[seg] + np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
    y = grid.y0 + (row + 0.5) * cell
    ax, ay, bx, by = a[seg, 0], a[seg, 1], b[seg, 0], b[seg, 1]
    lo, hi = _disc_run(ax, ay, y, reach)
    lo_b, hi_b = _disc_run(bx, by, y, reach)
    lo_band, hi_band = _band_run(ax, ay, bx - ax, by - ay, y, reach)
    lo = np.minimum(np.minimum(lo, lo_b), lo_band)
    hi = np.maximum(np.maximum(hi, hi_b), hi_band)
    # The centres x0 + (col + 0.5) cell within [lo, hi].
    col_lo = np.maximum(np.ceil((lo - grid.x0) / cell - 0.5), 0)
    col_hi = np.minimum(np.floor((hi - grid.x0) / cell - 0.5), nx - 1)
    keep = col_lo <= col_hi  # False for an empty run (inf, -inf) too
    row, col_lo, col_hi = row[keep], col_lo[keep].astype(np.int64), col_hi[keep].astype(np.int64)
    if not row.size:
        return
    r0, c0 = int(row.min()), int(col_lo.min())
    h, w = int(row.max()) - r0 + 1, int(col_hi.max()) - c0 + 2
    starts = np.bincount((row - r0) * w + col_lo - c0, minlength=h * w)
    ends = np.bincount((row - r0) * w + col_hi - c0 + 1, minlength=h * w)
    runs = np.cumsum((starts - ends).reshape(h, w), axis=1)[:, :-1]
    mask[r0:r0 + h, c0:c0 + w - 1] |= runs > 0


def _disc_run(px: np.ndarray, py: np.ndarray, y: np.ndarray, reach: float
              ) -> tuple[np.ndarray, np.ndarray]:
    """Where the row at height `y` crosses the disc of radius `reach` round (px, py), as
    x from lo to hi; (inf, -inf) where it misses."""
    dy = y - py
    h2 = reach * reach - dy * dy
    inside = h2 >= 0
    h = np.sqrt(np.where(inside, h2, 0.0))
    return np.where(inside, px - h, np.inf), np.where(inside, px + h, -np.inf)


def _band_run(ax: np.ndarray, ay: np.ndarray, ex: np.ndarray, ey: np.ndarray, y: np.ndarray,
              reach: float) -> tuple[np.ndarray, np.ndarray]:
    """Where the row at height `y` crosses the band beside the segment from a along e:
    the points p with 0 <= (p - a).e <= |e|^2 and |(p - a) x e| <= reach |e|, both linear
    in u = x - ax along the row; (inf, -inf) where it misses or the segment is a point."""
    length2 = ex * ex + ey * ey
    along = (y - ay) * ey  # (p - a).e = u ex + along
    across = (y - ay) * ex  # (p - a) x e = u ey - across
    width = reach * np.sqrt(length2)
    lo = np.full(len(y), -np.inf)
    hi = np.full(len(y), np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        for slope, start, stop in ((ex, -along, length2 - along),
                                   (ey, across - width, across + width)):
            # start <= u * slope <= stop; a row parallel to the bound is all in or all out
            u0, u1 = start / slope, stop / slope
            flat_in = (start <= 0) & (0 <= stop)
            lo = np.maximum(lo, np.where(slope != 0, np.minimum(u0, u1),
                                         np.where(flat_in, -np.inf, np.inf)))
            hi = np.minimum(hi, np.where(slope != 0, np.maximum(u0, u1),
                                         np.where(flat_in, np.inf, -np.inf)))
    hit = (length2 > 0) & (lo <= hi)
    return np.where(hit, ax + lo, np.inf), np.where(hit, ax + hi, -np.inf)


@dataclass(frozen=True)
class MapScores:
    """A map's scores (ratios are None where undefined, e.g. no obstacle predicted)."""

    precision: float | None
    recall: float | None
    f1: float | None
    iou: float | None
    precision_tol: float | None  # with one cell of tolerance
    recall_tol: float | None
    f1_tol: float | None
    iou_tol: float | None
    coverage: float | None  # known / observable
    map_score: float  # sum of squared differences, 0 is perfect
    match: float  # Martin-Moravec, bits
    observable: int  # cells scored
    known: int  # of those, known to the map
    unknown: int  # observable cells the map does not know (never counted as free)
    unknown_occupied: int  # of those, obstacles in the truth
    undecided: int  # known cells at exactly 0.5 (e.g. a conflict label)
    occupied_truth: int  # decided cells that are obstacles in the truth
    occupied_map: int  # decided cells the map calls occupied

    def to_json(self) -> dict[str, Any]:
        """The scores as a JSON-ready dict: ratios to 4 decimals, sums to 3."""
        out: dict[str, Any] = {}
        for name, value in asdict(self).items():
            if isinstance(value, float):
                value = round(value, 3 if name in ("map_score", "match") else 4)
            out[name] = value
        return out


def _ratio(num: float, den: float) -> float | None:
    return None if den == 0 else num / den


def _f1(precision: float | None, recall: float | None) -> float | None:
    if precision is None or recall is None:
        return None
    return 0.0 if precision + recall == 0 else 2 * precision * recall / (precision + recall)


def _near(mask: np.ndarray) -> np.ndarray:
    """Cells with a True cell within their 3 x 3 neighbourhood."""
    padded = np.pad(mask, 1)
    ny, nx = mask.shape
    out = np.zeros_like(mask)
    for dr in range(3):
        for dc in range(3):
            out |= padded[dr:dr + ny, dc:dc + nx]
    return out


def score_map(prob: np.ndarray, truth: np.ndarray, observable: np.ndarray,
              known: np.ndarray | None = None) -> MapScores:
    """Score `prob` against `truth` (bool or 0/1) over the `observable` cells. `known`
    defaults to prob != 0.5; give the map's `known_mask()` to count its 0.5 cells (e.g.
    conflicts) as covered."""
    prob = np.asarray(prob, dtype=float)
    truth = np.asarray(truth).astype(bool)
    observable = np.asarray(observable, dtype=bool)
    if not prob.shape == truth.shape == observable.shape:
        raise ValueError(f"prob {prob.shape}, truth {truth.shape} and observable "
                         f"{observable.shape} must have one shape")
    known = prob != THRESHOLD if known is None else np.asarray(known, dtype=bool)
    # A row of cells (as in a hand-made case) is a grid one cell high.
    prob, truth, observable, known = (np.atleast_2d(a) for a in (prob, truth, observable,
                                                                 known))
    known_obs = observable & known
    decided = known_obs & (prob != THRESHOLD)
    predicted = decided & (prob > THRESHOLD)
    actual = decided & truth

    tp = int(np.count_nonzero(predicted & truth))
    n_pred, n_true = int(np.count_nonzero(predicted)), int(np.count_nonzero(actual))
    fp, fn = n_pred - tp, n_true - tp
    precision, recall = _ratio(tp, n_pred), _ratio(tp, n_true)

    # Tolerance: match against the whole truth and the whole prediction, count in `decided`.
    tp_pred = int(np.count_nonzero(predicted & _near(truth)))
    tp_true = int(np.count_nonzero(actual & _near(prob > THRESHOLD)))
    precision_tol, recall_tol = _ratio(tp_pred, n_pred), _ratio(tp_true, n_true)
    tp_tol = (tp_pred + tp_true) / 2  # equals tp when the tolerance finds nothing more
    fp_tol, fn_tol = n_pred - tp_pred, n_true - tp_true

    q = truth.astype(float)
    either = observable & ((prob != THRESHOLD) | (q != THRESHOLD))
    map_score = float(np.sum((prob[either] - q[either]) ** 2))
    p = np.clip(prob[known_obs], MATCH_CLIP, 1.0 - MATCH_CLIP)
    qk = q[known_obs]
    match = float(np.sum(1.0 + np.log2(p * qk + (1.0 - p) * (1.0 - qk))))

    n_obs, n_known = int(np.count_nonzero(observable)), int(np.count_nonzero(known_obs))
    unknown = observable & ~known
    return MapScores(
        precision=precision, recall=recall, f1=_f1(precision, recall),
        iou=_ratio(tp, tp + fp + fn),
        precision_tol=precision_tol, recall_tol=recall_tol,
        f1_tol=_f1(precision_tol, recall_tol), iou_tol=_ratio(tp_tol, tp_tol + fp_tol + fn_tol),
        coverage=_ratio(n_known, n_obs), map_score=map_score, match=match,
        observable=n_obs, known=n_known, unknown=int(np.count_nonzero(unknown)),
        unknown_occupied=int(np.count_nonzero(unknown & truth)),
        undecided=n_known - int(np.count_nonzero(decided)),
        occupied_truth=n_true, occupied_map=n_pred,
    )
