"""The map view's mouse and keys: a click sets the goal, dragging from there its heading;
right or middle drag pans; the wheel zooms about the cursor; F fits, + and - zoom
(`MapMouse`, a part of `MapView`)."""

from __future__ import annotations

import math

from PySide6.QtCore import QPointF, Qt

from exmor.behaviours.percept import Goal

DRAG_PIXELS = 6  # a press that moves less than this is a click
ZOOM_STEP = 1.15
MIN_SCALE, MAX_SCALE = 0.05, 60.0  # pixels per mm


class MapMouse:
    """The mouse, wheel and key events of `MapView`; their state is the view's."""

    def mousePressEvent(self, event) -> None:  # noqa: N802
        pos = event.position()
        if not self.connected:
            return  # no session: no goal to set, nothing to pan
        if event.button() == Qt.MouseButton.LeftButton:
            self._press = (pos, self.start_point(pos))
            self._drag_to = None
        elif event.button() in (Qt.MouseButton.RightButton, Qt.MouseButton.MiddleButton):
            self._pan_from = pos
            self.setCursor(Qt.CursorShape.ClosedHandCursor)

    def mouseMoveEvent(self, event) -> None:  # noqa: N802
        pos = event.position()
        if self._pan_from is not None:
            delta = pos - self._pan_from
            self._pan_from = pos
            self._centre = QPointF(self._centre.x() - delta.x() / self._scale,
                                   self._centre.y() + delta.y() / self._scale)
            self._auto_fit = False
            self.update()
        elif self._press is not None:
            moved = pos - self._press[0]
            if abs(moved.x()) + abs(moved.y()) >= DRAG_PIXELS:
                self._drag_to = self.start_point(pos)
                self.update()

    def mouseReleaseEvent(self, event) -> None:  # noqa: N802
        if event.button() == Qt.MouseButton.LeftButton and self._press is not None:
            origin = self._press[1]
            heading = None
            if self._drag_to is not None:
                heading = math.degrees(math.atan2(self._drag_to.y() - origin.y(),
                                                  self._drag_to.x() - origin.x()))
            self._press = self._drag_to = None
            self.update()
            self.goal_picked.emit(Goal(round(origin.x(), 1), round(origin.y(), 1),
                                       None if heading is None else round(heading, 1)))
        elif self._pan_from is not None:
            self._pan_from = None
            self.unsetCursor()

    def wheelEvent(self, event) -> None:  # noqa: N802
        steps = event.angleDelta().y() / 120.0
        if steps:
            self.zoom(ZOOM_STEP ** steps, event.position())

    def zoom(self, factor: float, about: QPointF | None = None) -> None:
        """Zoom by `factor`, keeping the point under `about` (widget pixels) in place."""
        about = about if about is not None else QPointF(self.width() / 2, self.height() / 2)
        inverse, _ = self.scene_transform().inverted()
        fixed = inverse.map(about)
        self._scale = min(max(self._scale * factor, MIN_SCALE), MAX_SCALE)
        self._centre = QPointF(fixed.x() - (about.x() - self.width() / 2) / self._scale,
                               fixed.y() + (about.y() - self.height() / 2) / self._scale)
        self._auto_fit = False
        self.update()

    def keyPressEvent(self, event) -> None:  # noqa: N802
        key = event.key()
        if key == Qt.Key.Key_F:
            self._auto_fit = True
            self.fit()
        elif key in (Qt.Key.Key_Plus, Qt.Key.Key_Equal):
            self.zoom(ZOOM_STEP)
        elif key == Qt.Key.Key_Minus:
            self.zoom(1 / ZOOM_STEP)
        else:
            super().keyPressEvent(event)

    def resizeEvent(self, event) -> None:  # noqa: N802
        if self._auto_fit:
            self.fit()
        super().resizeEvent(event)
