"""The map view's overlay: the legend on its pale backing, the scale bar and the hint
(`MapOverlay`, a part of `MapView`, drawn into a cached layer)."""

from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QPainter

from exmor.gui import map_paint as paint

LEGEND_BACKING = QColor(255, 255, 255, 200)
"""Under the legend: white, mostly opaque, so that the labels read over any map."""



class MapOverlay:
    """The legend, scale bar and hint of `MapView`; their state is the view's."""

    def _paint_overlay(self, painter: QPainter) -> None:
        painter.setPen(QColor(40, 40, 40))
        metrics = painter.fontMetrics()
        line = metrics.height()
        y = 6 + line
        entries = [(paint.ODOMETRY_COLOUR, Qt.PenStyle.DashLine,
                    "odometry: the robot's belief")]
        if self.world is not None:
            entries.insert(0, (paint.TRUE_COLOUR, Qt.PenStyle.SolidLine,
                               "true pose and path (twin)"))
        if self.previous_shown():  # two runs on the map: say which one is this one
            first = entries[0]
            entries[0] = (first[0], first[1], f"this run: {first[2]}")
        entries.append((paint.GOAL_COLOUR, Qt.PenStyle.SolidLine, "goal"))
        if self.previous_shown():
            entries.append((paint.PREVIOUS_COLOUR, Qt.PenStyle.SolidLine, self.previous.label))
        self._paint_legend_backing(painter, entries, line)
        for colour, style, label in entries:
            width = paint.PREVIOUS_WIDTH if colour is paint.PREVIOUS_COLOUR else 2.5
            painter.setPen(paint.pen(colour, width, style))
            painter.drawLine(QPointF(10, y - line / 3), QPointF(34, y - line / 3))
            painter.setPen(QColor(40, 40, 40))
            painter.drawText(QPointF(40, y), label)
            y += line + 2
        if self._exploring():
            painter.drawText(QPointF(10, y), "sectors:")
            x = 10 + metrics.horizontalAdvance("sectors: ")
            for state, fill in paint.SECTOR_FILLS.items():
                swatch = QColor(fill)
                swatch.setAlpha(min(255, fill.alpha() * 2))
                painter.fillRect(QRectF(x, y - line * 0.7, 14, line * 0.7), swatch)
                painter.drawText(QPointF(x + 18, y), state)
                x += 26 + metrics.horizontalAdvance(state)
            painter.setPen(paint.pen(paint.SECTOR_TARGET, 2.5))
            painter.drawRect(QRectF(x, y - line * 0.7, 14, line * 0.7))
            painter.setPen(QColor(40, 40, 40))
            painter.drawText(QPointF(x + 18, y), "next")
            y += line + 2
        self._paint_scale_bar(painter)
        painter.setPen(QColor(90, 90, 90))
        room = self.width() - 150  # keep clear of the scale bar
        if room > 80:
            hint = metrics.elidedText(self.hint, Qt.TextElideMode.ElideRight, room)
            painter.drawText(QRectF(self.width() - room - 8, self.height() - line - 6, room,
                                    line), Qt.AlignmentFlag.AlignRight, hint)

    def _paint_legend_backing(self, painter: QPainter, entries: list, line: int) -> None:
        """A pale panel under the legend, so that it stays readable over sectors and maps."""
        metrics = painter.fontMetrics()
        width = max(40 + metrics.horizontalAdvance(label) for _, _, label in entries)
        rows = len(entries)
        if self._exploring():
            sectors = metrics.horizontalAdvance("sectors: ") + sum(
                26 + metrics.horizontalAdvance(state) for state in paint.SECTOR_FILLS)
            width = max(width, 10 + sectors + 18 + metrics.horizontalAdvance("next"))
            rows += 1
        painter.save()
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(LEGEND_BACKING)
        painter.drawRoundedRect(QRectF(4, 4, width + 10, rows * (line + 2) + 6), 4, 4)
        painter.restore()

    def _paint_scale_bar(self, painter: QPainter) -> None:
        mm = 100.0
        while mm * self._scale > 160 and mm > 1:
            mm /= 10
        while mm * self._scale < 40:
            mm *= 2 if str(int(mm))[0] == "1" else 2.5
        length = mm * self._scale
        x, y = 12.0, self.height() - 30.0
        painter.setPen(paint.pen(QColor(40, 40, 40), 2))
        painter.drawLine(QPointF(x, y), QPointF(x + length, y))
        painter.drawLine(QPointF(x, y - 4), QPointF(x, y + 4))
        painter.drawLine(QPointF(x + length, y - 4), QPointF(x + length, y + 4))
        painter.drawText(QPointF(x, y - 6), f"{mm:g} mm")
