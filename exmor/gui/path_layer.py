"""The paths travelled, drawn once into an image and then extended by their new points.

Stroking a long antialiased polyline is the most expensive thing the map view draws (tens
of milliseconds for a few thousand points), and while the GUI thread holds the GIL the
control loop waits. Paths only grow during a run, so the view keeps them in an image in
widget pixels and draws only the segments added since the last frame; the image is
redrawn whole only when the view moves (zoom, pan, resize) or a new run begins.
"""

from __future__ import annotations

from collections.abc import Sequence

from PySide6.QtCore import QPointF, QSize, Qt
from PySide6.QtGui import QColor, QImage, QPainter, QPolygonF, QTransform

from exmor.gui.map_paint import pen


class PathLayer:
    """Several growing paths (drawn in order, each with its colour and width)."""

    def __init__(self, styles: Sequence[tuple[QColor, float]]) -> None:
        self.styles = list(styles)
        self.image: QImage | None = None
        self._key: tuple | None = None
        self._drawn = [0] * len(self.styles)  # points of each path already drawn
        self._firsts: list[tuple[float, float] | None] = [None] * len(self.styles)

    def invalidate(self) -> None:
        self._key = None

    def render(self, size: QSize, ratio: float, transform: QTransform,
               paths: Sequence[Sequence[tuple[float, float]]]) -> QImage:
        """The layer for these paths, seen through `transform` (start frame to pixels)."""
        key = (size.width(), size.height(), ratio, transform)
        firsts = [path[0] if path else None for path in paths]
        restart = (key != self._key or self.image is None or firsts != self._firsts
                   or any(len(p) < n for p, n in zip(paths, self._drawn)))
        if restart:
            self.image = QImage(max(1, int(size.width() * ratio)),
                                max(1, int(size.height() * ratio)),
                                QImage.Format.Format_ARGB32_Premultiplied)
            self.image.setDevicePixelRatio(ratio)
            self.image.fill(Qt.GlobalColor.transparent)
            self._key, self._firsts = key, firsts
            self._drawn = [0] * len(self.styles)
        painter = QPainter(self.image)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        painter.setTransform(transform)
        for i, ((colour, width), path) in enumerate(zip(self.styles, paths)):
            start = max(self._drawn[i] - 1, 0)  # join on to the last point drawn
            if len(path) - start >= 2:
                painter.setPen(pen(colour, width))
                painter.drawPolyline(QPolygonF([QPointF(x, y) for x, y in path[start:]]))
            self._drawn[i] = len(path)
        painter.end()
        return self.image
