"""The sensors panel: what each of the eight IR sensors reads, in the rules' words.

For each sensor the raw value, the distance in mm from the calibration, the named value
it falls in (the smallest `ir` name it is below: "< close", so a student sees which test
of a rule holds) and the ambient light; below, the level that acted, the rule that fired
on the last tick and why: each rule on the path with its tests and the values they met
(`0: ir2 = 38 < far (60) → #3`). The explanation comes from an injected `explainer`
(exmor.session.explain in the window), asked once per record shown, at display rate.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (QHeaderView, QLabel, QTableWidget, QTableWidgetItem,
                               QVBoxLayout, QWidget)

from exmor.body import SENSOR_COUNT, SENSOR_NAMES
from exmor.language import DEFAULT_NAMES, NamedValues
from exmor.rules.explain import Explanation
from exmor.session.records import TickRecord

COLUMNS = ("sensor", "raw", "mm", "named", "ambient")

Explainer = Callable[[TickRecord], "Explanation | None"]
"""Why a record's rule fired (None: nothing to explain, e.g. a fuzzy controller)."""


def named_band(distance: float, table: Mapping[str, float]) -> str:
    """The smallest named distance that `distance` is below ("< close"), or what lies
    beyond them all ("≥ far", "nothing seen")."""
    if not math.isfinite(distance):
        return "nothing seen"
    ordered = sorted(table.items(), key=lambda item: item[1])
    for name, value in ordered:
        if distance < value:
            return f"< {name}"
    return f"≥ {ordered[-1][0]}" if ordered else ""


class SensorsPanel(QWidget):
    """A table of the eight sensors and the last tick's decision."""

    def set_sensor_names(self, names: tuple[str, ...]) -> None:
        """Name the rows by where the robot driven has its sensors (`Body.sensor_names`)."""
        for row, name in enumerate(names):
            self._set(row, 0, f"{row} {name}", align=Qt.AlignmentFlag.AlignLeft)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.names: NamedValues = DEFAULT_NAMES
        self.table = QTableWidget(SENSOR_COUNT, len(COLUMNS))
        self.table.setHorizontalHeaderLabels(list(COLUMNS))
        self.table.verticalHeader().setVisible(False)
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.table.setSelectionMode(QTableWidget.SelectionMode.NoSelection)
        self.table.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        header = self.table.horizontalHeader()
        header.setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(3, QHeaderView.ResizeMode.Stretch)
        self.table.verticalHeader().setDefaultSectionSize(
            self.table.fontMetrics().height() + 6)
        self.set_sensor_names(SENSOR_NAMES)
        for row in range(SENSOR_COUNT):
            for col in range(1, len(COLUMNS)):
                self._set(row, col, "–")
        self.table.setToolTip("ir0..ir7 as the rules see them; 'named': the smallest "
                              "sensor distance name the reading is below")
        self.level_label = QLabel("level: –")
        self.fired_label = QLabel("rule: –")
        self.command_label = QLabel("command: –")
        self.why_label = QLabel("")
        self.why_label.setToolTip("each rule on the path: its tests with the values they "
                                  "met, and where it led (a test that failed says 'not')")
        self.why_label.hide()
        self.explainer: Explainer | None = None
        self._explained: TickRecord | None = None
        for label in (self.level_label, self.fired_label, self.why_label,
                      self.command_label):
            label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.table)
        layout.addWidget(self.level_label)
        layout.addWidget(self.fired_label)
        layout.addWidget(self.why_label)
        layout.addWidget(self.command_label)
        layout.addStretch(1)
        height = (self.table.verticalHeader().defaultSectionSize() * SENSOR_COUNT
                  + self.table.horizontalHeader().sizeHint().height()
                  + 2 * self.table.frameWidth())
        self.table.setMinimumHeight(height)
        self.table.setMaximumHeight(height)

    def set_names(self, names: NamedValues) -> None:
        self.names = names

    def set_explainer(self, explainer: Explainer | None) -> None:
        """Where the panel asks why a record's rule fired (None: it only names the rule)."""
        self.explainer = explainer
        self._explained = None

    def show_record(self, record: TickRecord | None) -> None:
        """Fill the table from one tick (None: empty)."""
        if record is None:
            for row in range(SENSOR_COUNT):
                for col in range(1, len(COLUMNS)):
                    self._set(row, col, "–")
            self.level_label.setText("level: –")
            self.fired_label.setText("rule: –")
            self.command_label.setText("command: –")
            self._explained = None
            self._show_why(None)
            return
        table = self.names.table("ir")
        near_mm = self.names.get("ir", "near")
        # Forty cells change at once: tell the view once, not per cell (each cell's own
        # change signal costs more than the text; the GIL is the control loop's too).
        model = self.table.model()
        model.blockSignals(True)
        try:
            self._fill(record, table, near_mm)
        finally:
            model.blockSignals(False)
        self.table.viewport().update()
        level = record.level or "none (stopped)"
        self._label(self.level_label, f"level: {level}")
        visited = " → ".join(record.visited)
        fired = record.fired or "silent"
        trace = f"   (visited {visited})" if visited else ""
        self._label(self.fired_label, f"rule: {fired}{trace}")
        if record is not self._explained:  # the same tick shown again: nothing to do
            self._explained = record
            self._show_why(self.explainer(record) if self.explainer is not None else None)
        left, right = record.wheels
        self._label(self.command_label, f"command: v = {record.command.v:.0f} mm/s, phi = "
                                        f"{record.command.phi:.0f} °/s  (D,{left},{right})")

    def _fill(self, record: TickRecord, table, near_mm: float | None) -> None:
        for row in range(SENSOR_COUNT):
            distance = record.distances[row]
            band = named_band(distance, table)
            self._set(row, 1, str(record.raw[row]))
            self._set(row, 2, f"{distance:.0f}" if math.isfinite(distance) else "∞")
            item = self._set(row, 3, band, align=Qt.AlignmentFlag.AlignLeft)
            near = near_mm is not None and distance < near_mm
            colour = "#c00000" if near else "#202020" if math.isfinite(distance) else "#909090"
            if item.foreground().color().name() != colour:
                item.setForeground(QColor(colour))
            self._set(row, 4, str(record.ambient[row]))

    def _show_why(self, explanation: Explanation | None) -> None:
        if explanation is None:
            self.why_label.hide()
            self._label(self.why_label, "")
            return
        lines = explanation.lines()
        self._label(self.why_label, "why:\n" + "\n".join(f"   {line}" for line in lines))
        self.why_label.show()

    @staticmethod
    def _label(label: QLabel, text: str) -> None:
        if label.text() != text:
            label.setText(text)

    def cell(self, row: int, col: int) -> str:
        item = self.table.item(row, col)
        return item.text() if item is not None else ""

    def _set(self, row: int, col: int, text: str,
             align: Qt.AlignmentFlag = Qt.AlignmentFlag.AlignRight) -> QTableWidgetItem:
        item = self.table.item(row, col)
        if item is None:
            item = QTableWidgetItem()
            item.setTextAlignment(align | Qt.AlignmentFlag.AlignVCenter)
            self.table.setItem(row, col, item)
        if item.text() != text:
            item.setText(text)
        return item
