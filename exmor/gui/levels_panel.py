"""Choosing the level to run and, per movement level, its controller.

A level runs with all the levels below it (docs/behaviours.md). Each movement level has a
controller: a decision tree from a rule file, or a fuzzy controller from an .fcl file
(the forward level may also have none: it then drives straight). Should the core refuse a
kind for a level, the choice is shown disabled, with the core's own message saying why.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (QComboBox, QDoubleSpinBox, QFileDialog, QFormLayout,
                               QHBoxLayout, QLabel, QPushButton, QSizePolicy, QToolButton,
                               QWidget)

from exmor.behaviours.levels import LEVEL_ORDER
from exmor.gui.host import SessionHost
from exmor.gui.resources import examples_dir
from exmor.language import Diagnostic
from exmor.language_registry import LANGUAGES, language_of
from exmor.maps import METHODS
from exmor.session.session import State

EXPLORE_TIP = ("explore the whole closed environment by virtual sectors (the paper's "
               "level 5): follow the outer wall, then visit every sector")
LEVEL_TIPS = {
    "avoid": "avoid obstacles only: the robot stands still when nothing is near",
    "forward": "drive ahead, avoiding obstacles",
    "map": "drive ahead and build a map (passive level)",
    "goal": "drive to the goal (click on the map to set it)",
    "explore": EXPLORE_TIP,
}
CONTROLLED = ("avoid", "forward", "goal")


class WrappedLabel(QLabel):
    """A word-wrapped label that keeps the height its text needs at its width (a form
    layout gives a wrapped label the height of a narrower one, cutting its last lines)."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWordWrap(True)
        self.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)

    def setText(self, text: str) -> None:  # noqa: N802 - Qt's name
        super().setText(text)
        self._fit()

    def resizeEvent(self, event) -> None:  # noqa: N802 - Qt's name
        super().resizeEvent(event)
        self._fit()

    def _fit(self) -> None:
        needed = self.heightForWidth(self.width()) if self.text() else 0
        if needed != self.minimumHeight():
            self.setMinimumHeight(max(needed, 0))


class ControllerRow(QWidget):
    """One movement level's controller: its kind and its file."""

    def __init__(self, host: SessionHost, level: str, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.host = host
        self.level = level
        self.kind = QComboBox()
        for index, language in enumerate(LANGUAGES):
            self.kind.addItem(language.key, language.key)
            self.kind.setItemData(index, f"{language.kind} ({language.suffix})",
                                  Qt.ItemDataRole.ToolTipRole)
        self.kind.activated.connect(self._kind_chosen)
        self.file = QPushButton()
        self.file.setToolTip("choose the controller's file")
        self.file.setMinimumWidth(60)
        self.file.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Fixed)
        self.file.clicked.connect(self._choose)
        self.default = QToolButton(text="Default")
        self.default.setToolTip("the rules shipped with ExmoR" if level != "forward"
                                else "drive straight ahead (no rules)")
        self.default.clicked.connect(lambda: self._use(None))
        self.problem = WrappedLabel()
        self.problem.setStyleSheet("color: #b00000;")
        self.problem.hide()
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(self.kind)
        row.addWidget(self.file, 1)
        row.addWidget(self.default)
        self.refresh()

    def refresh(self) -> None:
        path = self.host.rules_path(self.level)
        if path is None:
            self.file.setText("straight (no rules)")
            self.file.setToolTip("the forward level drives straight ahead; choose a rule "
                                 "file (e.g. a wall follower) to steer it")
        else:
            self.file.setText(path.name)
            self.file.setToolTip(str(path))
        self.kind.setCurrentIndex(self.kind.findData(self._running_kind()))

    def _kind_chosen(self, index: int) -> None:
        """Another kind means another file: ask for it at once (the kind shown is always
        the kind of the controller that runs, so a cancelled choice puts it back)."""
        if self.kind.itemData(index) != self._running_kind():
            self._choose()

    def _running_kind(self) -> str:
        path = self.host.rules_path(self.level)
        return language_of(path).key

    def _choose(self) -> None:
        pattern = next(language.file_filter for language in LANGUAGES
                       if language.key == self.kind.currentData())
        current = self.host.rules_path(self.level)
        start = str(current.parent if current else examples_dir() / "rules")
        name, _ = QFileDialog.getOpenFileName(self, f"Controller of the {self.level} level",
                                              start, f"{pattern};;All files (*)")
        if name:
            self._use(Path(name))
        else:
            self.refresh()  # cancelled: the kind goes back to the controller that runs

    def _use(self, path: Path | None) -> bool:
        """Use a file (None: the default); a refusal is shown under the row."""
        outcome = self.host.set_rules_file(self.level, path)
        if isinstance(outcome, str):
            message, details = outcome, outcome
        else:
            errors = [d for d in outcome if d.is_error]
            message = problem_summary(errors, path)
            details = "\n".join(d.render() for d in errors)
        self.problem.setText(message)
        self.problem.setToolTip(details)
        self.problem.setVisible(bool(message))
        self.refresh()
        return not message


def problem_summary(errors: list[Diagnostic], path: Path | None) -> str:
    """What a refused file shows under its row: how many errors and the first, with its
    line and column, the file by name only (the tooltip has the path and every error), so
    that it reads in a narrow dock."""
    if not errors:
        return ""
    first = errors[0]
    where = f"line {first.line}, column {first.col}: " if first.line > 0 else ""
    hint = f" ({first.hint})" if first.hint else ""
    name = path.name if path is not None else Path(first.file).name
    more = len(errors) - 1
    rest = (f" — and {more} more error{'s' if more > 1 else ''} (point here to see them all)"
            if more else "")
    return f"{name} not used: {where}{first.message}{hint}{rest}"


class LevelsPanel(QWidget):
    """The level combo, the controllers of the movement levels, the time limit."""

    def __init__(self, host: SessionHost, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.host = host
        self.level = QComboBox()
        for i, name in enumerate(LEVEL_ORDER):
            self.level.addItem(name, name)
            self.level.setItemData(i, LEVEL_TIPS.get(name, ""), Qt.ItemDataRole.ToolTipRole)
        self.level.activated.connect(self._level_chosen)
        self.rows = {level: ControllerRow(host, level) for level in CONTROLLED}
        self.mapping = QComboBox()
        self.mapping.addItem("off", None)
        for method in METHODS:
            self.mapping.addItem(method, method)
        self.mapping.setToolTip("build a grid map while the robot moves (level 3; with the "
                                "levels forward and above)")
        self.mapping.activated.connect(self._mapping_chosen)
        self.time_limit = QDoubleSpinBox()
        self.time_limit.setRange(0, 36000)
        self.time_limit.setDecimals(0)
        self.time_limit.setSuffix(" s")
        self.time_limit.setSpecialValueText("none (until stopped)")
        self.time_limit.setToolTip("the run ends after this long on the run's clock "
                                   "(simulated time on the twin); a limit set while the "
                                   "robot runs applies to that run (Enter takes it)")
        self.time_limit.setKeyboardTracking(False)  # typing 120 must not end a run at 1
        self.time_limit.valueChanged.connect(
            lambda value: host.set_max_time(value if value > 0 else None))
        form = QFormLayout(self)
        form.setContentsMargins(4, 4, 4, 4)
        form.addRow("level", self.level)
        for level, row in self.rows.items():
            form.addRow(level, row)
            form.addRow("", row.problem)
        form.addRow("map", self.mapping)
        form.addRow("time limit", self.time_limit)
        host.session_changed.connect(self.refresh)
        host.options_changed.connect(self.refresh)  # the [map] method may have changed
        host.rules_changed.connect(lambda level: self.rows[level].refresh()
                                   if level in self.rows else None)
        self.refresh()

    def refresh(self) -> None:
        index = self.level.findData(self.host.experiment.level)
        self.level.setCurrentIndex(max(index, 0))
        grid = self.host.experiment.map
        method = grid.method if grid else None
        if method is None and self.host.experiment.level in ("map", "explore"):
            method = self.host.options.map.method  # these levels always map
        self.mapping.setCurrentIndex(max(self.mapping.findData(method), 0))
        max_time = self.host.experiment.max_time
        self.time_limit.blockSignals(True)
        self.time_limit.setValue(max_time or 0)
        self.time_limit.blockSignals(False)
        for row in self.rows.values():
            row.refresh()

    def update_state(self, state: State | None) -> None:
        busy = state in (State.RUNNING, State.PAUSED, State.STOPPING)
        self.level.setEnabled(not busy)
        self.mapping.setEnabled(not busy and self.host.experiment.level != "avoid")
        self.level.setToolTip("stop the run to change the level" if busy
                              else "the level to run, with all the levels below it")

    def _mapping_chosen(self, index: int) -> None:
        if not self.host.set_mapping(self.mapping.itemData(index)):
            self.refresh()

    def _level_chosen(self, index: int) -> None:
        level = self.level.itemData(index)
        if not self.host.set_level(level):
            self.refresh()
