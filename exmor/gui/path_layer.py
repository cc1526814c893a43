"""The paths travelled, drawn once into an image and then extended by their new points.

Stroking a long antialiased polyline is the most expensive thing the map view draws (about
7 µs a segment), and while the GUI thread holds the GIL the control loop waits. Paths only
grow during a run, so the view keeps them in an image in widget pixels and draws only the
segments added since the last frame; the image is redrawn whole only when the view moves
(zoom, pan, resize) or a new run begins. Before stroking, the new points are simplified in
pixel space (a point is dropped when it lies within `TOLERANCE_PX` of the line the kept
points run along), which leaves straight stretches a few segments long and the picture the
same to the eye.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from PySide6.QtCore import QPointF, QSize, Qt
from PySide6.QtGui import QColor, QImage, QPainter, QPolygonF, QTransform

from exmor.gui.map_paint import pen

TOLERANCE_PX = 0.4
"""How far (pixels) a dropped point may lie from the line drawn instead."""


@dataclass
class _Trace:
    """One path's drawing state: how many points were seen, the kept ones' tail."""

    seen: int = 0
    anchor: tuple[float, float] | None = None  # the last point drawn to
    direction: tuple[float, float] | None = None  # a later point fixing the line's way
    pending: tuple[float, float] | None = None  # the last point seen, not yet kept
    kept: list[tuple[float, float]] = field(default_factory=list)


Affine = tuple[float, float, float, float, float, float]
"""(m11, m21, dx, m12, m22, dy): x' = m11 x + m21 y + dx, y' = m12 x + m22 y + dy."""

IDENTITY: Affine = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0)


def simplify(points: Iterable[tuple[float, float]], trace: _Trace,
             tolerance: float = TOLERANCE_PX, to_pixels: Affine = IDENTITY) -> None:
    """Feed points, mapped to pixels by `to_pixels`, to `trace`, appending those that must
    be kept to `trace.kept` (a streaming Reumann-Witkam simplification). The state lives in
    locals and each point is mapped as it streams by (no arrays: converting a thousand
    tuples to numpy and back cost more than the simplification itself)."""
    a, b, c, d, e, f = to_pixels
    kept = trace.kept
    anchor, direction, pending = trace.anchor, trace.direction, trace.pending
    ux = uy = 0.0  # the unit vector from the anchor towards `direction`
    if anchor is not None and direction is not None:
        norm = math.hypot(direction[0] - anchor[0], direction[1] - anchor[1])
        ux, uy = (direction[0] - anchor[0]) / norm, (direction[1] - anchor[1]) / norm
    for mx, my in points:
        x, y = a * mx + b * my + c, d * mx + e * my + f
        if anchor is None:
            anchor = (x, y)
            kept.append(anchor)
            continue
        ax, ay = anchor
        if direction is None:
            norm = math.hypot(x - ax, y - ay)
            if norm > tolerance:
                direction = (x, y)
                ux, uy = (x - ax) / norm, (y - ay) / norm
            pending = (x, y)
            continue
        lx, ly = pending if pending is not None else anchor
        if abs((x - ax) * uy - (y - ay) * ux) > tolerance or (x - lx) * ux + (y - ly) * uy < 0:
            corner = pending if pending is not None else (x, y)  # off the line, or turned back
            kept.append(corner)
            anchor = corner
            norm = math.hypot(x - corner[0], y - corner[1])
            direction = (x, y) if norm > tolerance else None
            if direction is not None:
                ux, uy = (x - corner[0]) / norm, (y - corner[1]) / norm
        pending = (x, y)
    trace.anchor, trace.direction, trace.pending = anchor, direction, pending


class PathLayer:
    """Several growing paths (drawn in order, each with its colour and width)."""

    def __init__(self, styles: Sequence[tuple[QColor, float]]) -> None:
        self.styles = list(styles)
        self.image: QImage | None = None
        self.segments_drawn = 0  # since the last full redraw (for tests and benchmarks)
        self._key: tuple | None = None
        self._traces = [_Trace() for _ in self.styles]
        self._firsts: list[tuple[float, float] | None] = [None] * len(self.styles)

    def invalidate(self) -> None:
        self._key = None

    def render(self, size: QSize, ratio: float, transform: QTransform,
               paths: Sequence[Sequence[tuple[float, float]]]) -> QImage:
        """The layer for these paths, seen through `transform` (start frame to pixels)."""
        key = (size.width(), size.height(), ratio, transform)
        firsts = [path[0] if path else None for path in paths]
        restart = (key != self._key or self.image is None or firsts != self._firsts
                   or any(len(p) < t.seen for p, t in zip(paths, self._traces)))
        if restart:
            self.image = QImage(max(1, int(size.width() * ratio)),
                                max(1, int(size.height() * ratio)),
                                QImage.Format.Format_ARGB32_Premultiplied)
            self.image.setDevicePixelRatio(ratio)
            self.image.fill(Qt.GlobalColor.transparent)
            self._key, self._firsts = key, firsts
            self._traces = [_Trace() for _ in self.styles]
            self.segments_drawn = 0
        painter = QPainter(self.image)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        m = (transform.m11(), transform.m21(), transform.dx(),
             transform.m12(), transform.m22(), transform.dy())
        for (colour, width), path, trace in zip(self.styles, paths, self._traces):
            new = path[trace.seen:]
            trace.seen = len(path)
            if not new:
                continue
            start = trace.kept[-1] if trace.kept else None
            trace.kept = [start] if start is not None else []
            simplify(new, trace, to_pixels=m)
            line = trace.kept[:]
            if trace.pending is not None and trace.pending != line[-1]:
                line.append(trace.pending)  # reach the robot; redrawn when it is kept
            if len(line) >= 2:
                painter.setPen(pen(colour, width))
                painter.drawPolyline(QPolygonF([QPointF(x, y) for x, y in line]))
                self.segments_drawn += len(line) - 1
        painter.end()
        return self.image
