"""The named values editor: one table per category with its unit, checked on entry.

This is the paper's Figure 2 ("the distance 'close' means a range of 50 mm"): a word, its
number and the unit of its category. Every edit is checked by the core's own rule for
named values (`name_problem`), so a value outside the category's range is marked at once
with the range in the message, and the dialog cannot be accepted while one is wrong.
A name the defaults have cannot be removed (an options file can only add and change
names); a name the user added can.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (QHBoxLayout, QHeaderView, QLabel, QListWidget, QPushButton,
                               QTableWidget, QTableWidgetItem, QVBoxLayout, QWidget)

from exmor.language import CATEGORIES, DEFAULT_NAMES, NamedValues
from exmor.language.name_order import name_contradictions
from exmor.language.names import name_problem

BAD = QColor(255, 205, 205)


def category_range(key: str) -> str:
    """The allowed values of a category in words, e.g. "0..1023" or "at least 0 mm"."""
    cat = CATEGORIES[key]
    unit = f" {cat.unit}" if cat.unit else ""
    if cat.minimum is not None and cat.maximum is not None:
        return f"{cat.minimum:g}..{cat.maximum:g}{unit}"
    if cat.minimum is not None:
        return f"at least {cat.minimum:g}{unit}"
    return f"any number{unit}"


def _number(text: str) -> float | None:
    try:
        value = float(text.strip())
    except ValueError:
        return None
    return value


def decimal_comma_hint(text: str) -> str:
    """" (numbers take a decimal point: `4.5`)" for a number typed with a decimal comma,
    as German and French keyboards give it; "" for anything else."""
    fixed = text.strip().replace(",", ".", 1)
    if "," not in text or _number(fixed) is None:
        return ""
    return f" (numbers take a decimal point: `{fixed}`)"


class NamesEditor(QWidget):
    """Edits a NamedValues; `names()` gives the result, `problems()` what is wrong."""

    changed = Signal()

    def __init__(self, names: NamedValues, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._rows: dict[str, list[list[str]]] = {
            key: [[name, f"{names.value(key, name):g}"] for name in names.names(key)]
            for key in CATEGORIES}
        self._problems: dict[tuple[str, int], str] = {}
        self.categories = QListWidget()
        for key, cat in CATEGORIES.items():
            unit = f" ({cat.unit})" if cat.unit else ""
            self.categories.addItem(f"{key}: {cat.plural}{unit}")
        self.categories.setMaximumWidth(230)
        self.table = QTableWidget(0, 3)
        self.table.setHorizontalHeaderLabels(["name", "value", "unit"])
        self.table.verticalHeader().setVisible(False)
        header = self.table.horizontalHeader()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(2, QHeaderView.ResizeMode.ResizeToContents)
        self.range_label = QLabel()
        self.message = QLabel()
        self.message.setStyleSheet("color: #b00000;")
        self.message.setWordWrap(True)
        self.message.setMinimumHeight(3 * self.message.fontMetrics().height())
        self.message.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.warning = QLabel()
        self.warning.setStyleSheet("color: #9a5b00;")
        self.warning.setWordWrap(True)
        self.warning.hide()
        self.add_button = QPushButton("Add name")
        self.remove_button = QPushButton("Remove name")
        self.add_button.clicked.connect(self.add_row)
        self.remove_button.clicked.connect(self.remove_row)
        buttons = QHBoxLayout()
        buttons.addWidget(self.range_label, 1)
        buttons.addWidget(self.add_button)
        buttons.addWidget(self.remove_button)
        right = QVBoxLayout()
        right.addWidget(self.table, 1)
        right.addLayout(buttons)
        right.addWidget(self.message)
        right.addWidget(self.warning)
        layout = QHBoxLayout(self)
        layout.addWidget(self.categories)
        layout.addLayout(right, 1)
        self.categories.currentRowChanged.connect(self._show_category)
        self.table.itemChanged.connect(self._edited)
        self.table.currentCellChanged.connect(lambda *_: self._update_buttons())
        self.categories.setCurrentRow(0)

    @property
    def category(self) -> str:
        return list(CATEGORIES)[max(self.categories.currentRow(), 0)]

    def select_category(self, key: str) -> None:
        self.categories.setCurrentRow(list(CATEGORIES).index(key))

    def _show_category(self, index: int) -> None:
        key = self.category
        self.table.blockSignals(True)
        rows = self._rows[key]
        self.table.setRowCount(len(rows))
        unit = CATEGORIES[key].unit or "—"
        for r, (name, value) in enumerate(rows):
            self.table.setItem(r, 0, QTableWidgetItem(name))
            value_item = QTableWidgetItem(value)
            value_item.setTextAlignment(Qt.AlignmentFlag.AlignRight
                                        | Qt.AlignmentFlag.AlignVCenter)
            self.table.setItem(r, 1, value_item)
            unit_item = QTableWidgetItem(unit)
            unit_item.setFlags(unit_item.flags() & ~Qt.ItemFlag.ItemIsEditable)
            self.table.setItem(r, 2, unit_item)
            if DEFAULT_NAMES.get(key, name) is not None:
                name_item = self.table.item(r, 0)
                name_item.setFlags(name_item.flags() & ~Qt.ItemFlag.ItemIsEditable)
                name_item.setToolTip("a built-in name: its value can change, the name stays")
        self.table.blockSignals(False)
        self.range_label.setText(f"allowed: {category_range(key)}")
        self._mark()
        self._update_buttons()

    def set_value(self, key: str, name: str, text: str) -> str | None:
        """Type `text` as the value of `name` (as a user would); returns the problem."""
        self.select_category(key)
        for r, (row_name, _) in enumerate(self._rows[key]):
            if row_name == name:
                self.table.item(r, 1).setText(text)
                return self._problems.get((key, r))
        raise KeyError(name)

    def _edited(self, item: QTableWidgetItem) -> None:
        key, r = self.category, item.row()
        if item.column() in (0, 1):
            self._rows[key][r][item.column()] = item.text().strip()
        self._check(key, r)
        self._mark()
        self.changed.emit()

    def _check(self, key: str, r: int) -> None:
        name, text = self._rows[key][r]
        value = _number(text)
        if value is None:
            problem = f"`{text}` is not a number{decimal_comma_hint(text)}"
        else:
            problem = name_problem(key, name, value)
        others = [n for i, (n, _) in enumerate(self._rows[key]) if i != r]
        if problem is None and name in others:
            problem = f"`{name}` is already a name in this table"
        if problem is None:
            self._problems.pop((key, r), None)
        else:
            self._problems[(key, r)] = (f"names.{key}.{name}: {problem} "
                                        f"(allowed: {category_range(key)})")

    def _mark(self) -> None:
        key = self.category
        for r in range(self.table.rowCount()):
            bad = (key, r) in self._problems
            for c in (0, 1):
                item = self.table.item(r, c)
                if item is not None:
                    self.table.blockSignals(True)
                    item.setBackground(BAD if bad else QColor(0, 0, 0, 0))
                    self.table.blockSignals(False)
        self.message.setText("\n".join(self.problems()))
        warnings = self.warnings()
        self.warning.setText("\n".join(f"warning: {w}" for w in warnings))
        self.warning.setVisible(bool(warnings))

    def add_row(self) -> None:
        key = self.category
        taken = {n for n, _ in self._rows[key]}
        name = next(f"new_{i}" for i in range(1, 1000) if f"new_{i}" not in taken)
        low = CATEGORIES[key].minimum or 0.0
        self._rows[key].append([name, f"{low:g}"])
        self._show_category(self.categories.currentRow())
        self.table.setCurrentCell(len(self._rows[key]) - 1, 0)
        self.changed.emit()

    def remove_row(self) -> None:
        key, r = self.category, self.table.currentRow()
        if r < 0 or DEFAULT_NAMES.get(key, self._rows[key][r][0]) is not None:
            return
        del self._rows[key][r]
        self._problems = {k: v for k, v in self._problems.items() if k[0] != key}
        for i in range(len(self._rows[key])):
            self._check(key, i)
        self._show_category(self.categories.currentRow())
        self.changed.emit()

    def _update_buttons(self) -> None:
        key, r = self.category, self.table.currentRow()
        removable = (0 <= r < len(self._rows[key])
                     and DEFAULT_NAMES.get(key, self._rows[key][r][0]) is None)
        self.remove_button.setEnabled(removable)
        self.remove_button.setToolTip("" if removable else
                                      "only names you added can be removed")

    def problems(self) -> list[str]:
        return [self._problems[k] for k in sorted(self._problems)]

    def warnings(self) -> list[str]:
        """Named values that contradict their words (none while a value is wrong)."""
        try:
            names = self.names()
        except ValueError:
            return []
        return [c.render() for c in name_contradictions(names)]

    def names(self) -> NamedValues:
        """The edited names; ValueError while a value is wrong."""
        if self._problems:
            raise ValueError(self.problems()[0])
        return NamedValues({key: {name: float(text) for name, text in rows}
                            for key, rows in self._rows.items()})
