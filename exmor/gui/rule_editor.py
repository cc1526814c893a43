"""The rule editor: a level's decision tree, checked as you type, applied while it runs.

The text is checked by the core's compiler a moment after each change (the same check as
`exmor check`, for the level being edited and with the current named values); every
problem is underlined at its line and column and listed below, and a click on the list
jumps there. Apply hands the text to the host, which swaps the running program between two
ticks; Apply is disabled while the text has errors, and the core refuses a broken text
anyway. The rule that fired on the last tick gets a coloured line.
"""

from __future__ import annotations

import re
from pathlib import Path

from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtGui import QColor, QFont, QTextCharFormat, QTextCursor, QTextFormat
from PySide6.QtWidgets import (QComboBox, QFileDialog, QHBoxLayout, QLabel, QListWidget,
                               QListWidgetItem, QMessageBox, QPlainTextEdit, QPushButton,
                               QSizePolicy, QSplitter, QTextEdit, QToolButton, QVBoxLayout,
                               QWidget)

from exmor.atomic import write_text_atomically
from exmor.fuzzy.compiler import compile_fcl
from exmor.rules import Diagnostic, compile_rules, read_rules_text
from exmor.gui.highlighter import RulesHighlighter, utf16_offset
from exmor.gui.host import SessionHost
from exmor.gui.resources import examples_dir, is_shipped

CHECK_DELAY_MS = 300
"""Typing pauses this long before the text is checked."""

FIRED_COLOUR = QColor(255, 236, 150)
_RULE_START = re.compile(r"\s*(\d+)\s*:")
EDITABLE_LEVELS = ("avoid", "goal", "forward")


class RuleEditor(QWidget):
    """Edits the rules of one movement level (avoid, goal, or forward with a rule file)."""

    applied = Signal(str)  # the level whose program was swapped

    def __init__(self, host: SessionHost, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.host = host
        self.level = "avoid"
        self.path: Path | None = None
        self._saved_text = ""
        self._diagnostics: list[Diagnostic] = []
        self._fired_line: int | None = None

        self.level_box = QComboBox()
        self.level_box.setToolTip("whose rules to edit")
        self.file_label = QLabel()
        self.file_label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.file_label.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.open_button = QToolButton(text="Open…")
        self.save_button = QToolButton(text="Save")
        self.save_as_button = QToolButton(text="Save as…")
        self.revert_button = QToolButton(text="Revert")
        self.revert_button.setToolTip("back to the file as it is on disk")
        self.apply_button = QPushButton("Apply")
        self.apply_button.setToolTip("swap the running program for this text (between ticks)")
        self.edit = QPlainTextEdit()
        font = QFont("DejaVu Sans Mono")
        font.setStyleHint(QFont.StyleHint.Monospace)
        self.edit.setFont(font)
        self.edit.setLineWrapMode(QPlainTextEdit.LineWrapMode.NoWrap)
        self.highlighter = RulesHighlighter(self.edit.document(), host.options.names)
        self.problems = QListWidget()
        self.problems.setToolTip("click a problem to go there")
        self.problems.setWordWrap(True)
        self.status = QLabel()
        self.status.setWordWrap(True)

        top = QHBoxLayout()
        top.addWidget(QLabel("Rules of"))
        top.addWidget(self.level_box)
        top.addWidget(self.file_label, 1)
        buttons = QHBoxLayout()
        for button in (self.open_button, self.save_button, self.save_as_button,
                       self.revert_button):
            buttons.addWidget(button)
        buttons.addStretch(1)
        buttons.addWidget(self.apply_button)
        split = QSplitter(Qt.Orientation.Vertical)
        split.addWidget(self.edit)
        split.addWidget(self.problems)
        split.setStretchFactor(0, 5)
        split.setStretchFactor(1, 1)
        split.setSizes([600, 100])
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addLayout(top)
        layout.addLayout(buttons)
        layout.addWidget(split, 1)
        layout.addWidget(self.status)

        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(CHECK_DELAY_MS)
        self._timer.timeout.connect(self.check)
        self.edit.textChanged.connect(self._timer.start)
        self.edit.textChanged.connect(self._update_title)
        self.problems.itemClicked.connect(self._jump_to_item)
        self.apply_button.clicked.connect(self.apply)
        self.open_button.clicked.connect(self._ask_open)
        self.save_button.clicked.connect(self.save)
        self.save_as_button.clicked.connect(self._ask_save_as)
        self.revert_button.clicked.connect(self.revert)
        self.level_box.activated.connect(lambda _: self.show_level(self.level_box.currentData()))
        host.session_changed.connect(self._session_changed)
        host.rules_changed.connect(self._rules_changed)
        host.options_changed.connect(self._names_changed)
        self._shown_for = host.experiment.level
        self._fill_levels()
        self.show_level(self._default_level())

    # -- what is shown --------------------------------------------------------------

    @property
    def text(self) -> str:
        return self.edit.toPlainText()

    @property
    def modified(self) -> bool:
        return self.text != self._saved_text

    @property
    def diagnostics(self) -> list[Diagnostic]:
        return list(self._diagnostics)

    def _default_level(self) -> str:
        return "goal" if self.host.experiment.level == "goal" else "avoid"

    def _fill_levels(self) -> None:
        self.level_box.clear()
        for level in EDITABLE_LEVELS:
            if level == "forward" and self.host.rules_path("forward") is None:
                continue
            self.level_box.addItem(level, level)
        index = self.level_box.findData(self.level)
        self.level_box.setCurrentIndex(max(index, 0))

    def show_level(self, level: str) -> None:
        """Show the rules a level runs now: the text applied last, else its file."""
        self.level = level
        index = self.level_box.findData(level)
        if index >= 0:
            self.level_box.setCurrentIndex(index)
        applied = self.host.choices.applied.get(level)
        if applied is not None:
            text, source = applied
            path = None if source.startswith("<") else Path(source)  # "<editor>": no file
            self._load(text, path, saved=None if path else "")
            return
        path = self.host.rules_path(level)
        if path is None:
            self._load("", None, saved="")
            return
        self.open_file(path)

    def open_file(self, path: Path) -> bool:
        """Load a rule file into the editor (not applied until Apply)."""
        text, problems = read_rules_text(path)
        if text is None:
            self.status.setText("; ".join(d.render() for d in problems))
            return False
        self._load(text, Path(path), saved=text)
        return True

    def _load(self, text: str, path: Path | None, *, saved: str | None) -> None:
        self.path = path
        self.edit.setPlainText(text)
        if saved is None and path is not None:  # an applied text: compare with its file
            disk, _ = read_rules_text(path)
            saved = disk if disk is not None else ""
        self._saved_text = text if saved is None else saved
        self._fired_line = None
        self._update_title()
        self.check()

    def _update_title(self) -> None:
        name = self.path.name if self.path else "(no file)"
        where = " (shipped with ExmoR)" if self.path and is_shipped(self.path) else ""
        star = " •modified" if self.modified else ""
        self.file_label.setText(f"{name}{where}{star}")
        self.file_label.setToolTip(str(self.path) if self.path else "")
        self.revert_button.setEnabled(self.path is not None and self.modified)

    # -- checking -------------------------------------------------------------------

    def check(self) -> list[Diagnostic]:
        """Check the text for the level now (the debounce timer calls this)."""
        self._timer.stop()
        source = str(self.path) if self.path else "<editor>"
        compile_text = compile_fcl if source.lower().endswith(".fcl") else compile_rules
        result = compile_text(self.text, source, names=self.host.options.names,
                              level=self.level)
        self._diagnostics = sorted(result.diagnostics, key=lambda d: (d.line, d.col))
        self._show_problems()
        self._update_selections()
        has_errors = any(d.is_error for d in self._diagnostics)
        running = self.host.controller(self.level) is not None
        self.apply_button.setEnabled(not has_errors and running)
        if has_errors:
            count = sum(d.is_error for d in self._diagnostics)
            self.status.setText(f"{count} error{'s' * (count != 1)}: Apply is disabled "
                                "until the text is correct")
        elif not running:
            self.status.setText(f"no {self.level} level runs now: choose that level to "
                                "apply these rules")
        else:
            rules = len(result.program.rules) if result.program else 0
            self.status.setText(f"ok, {rules} rules")
        return self.diagnostics

    def _show_problems(self) -> None:
        self.problems.clear()
        for d in self._diagnostics:
            where = f"{d.line}:{d.col}" if d.line > 0 else "file"
            hint = f" ({d.hint})" if d.hint else ""
            item = QListWidgetItem(f"{where}  {d.severity}: {d.message}{hint}")
            item.setForeground(QColor("#c00000" if d.is_error else "#a06000"))
            item.setData(Qt.ItemDataRole.UserRole, (d.line, d.col))
            self.problems.addItem(item)

    def _update_selections(self) -> None:
        selections = []
        document = self.edit.document()
        if self._fired_line is not None:
            block = document.findBlockByNumber(self._fired_line - 1)
            if block.isValid():
                sel = QTextEdit.ExtraSelection()
                sel.format.setBackground(FIRED_COLOUR)
                sel.format.setProperty(QTextFormat.Property.FullWidthSelection, True)
                sel.cursor = QTextCursor(block)
                selections.append(sel)
        for d in self._diagnostics:
            block = document.findBlockByNumber(d.line - 1)
            if d.line <= 0 or not block.isValid():
                continue
            line = block.text()
            start = min(max(d.col - 1, 0), max(len(line) - 1, 0))
            end = max(min(d.end_col - 1, len(line)), start + 1)
            cursor = QTextCursor(block)
            cursor.setPosition(block.position() + utf16_offset(line, start))
            cursor.setPosition(block.position() + min(utf16_offset(line, end),
                                                      block.length() - 1),
                               QTextCursor.MoveMode.KeepAnchor)
            sel = QTextEdit.ExtraSelection()
            sel.format.setUnderlineStyle(QTextCharFormat.UnderlineStyle.WaveUnderline)
            sel.format.setUnderlineColor(QColor("#e00000" if d.is_error else "#e09000"))
            sel.format.setBackground(QColor(255, 214, 214) if d.is_error
                                     else QColor(255, 238, 200))
            sel.format.setToolTip(d.render())
            sel.cursor = cursor
            selections.append(sel)
        self.edit.setExtraSelections(selections)

    def jump_to(self, line: int, col: int) -> None:
        """Put the cursor at a diagnostic's place (1-based line and column)."""
        block = self.edit.document().findBlockByNumber(max(line, 1) - 1)
        if not block.isValid():
            return
        text = block.text()
        cursor = QTextCursor(block)
        cursor.setPosition(block.position() + utf16_offset(text, min(max(col - 1, 0),
                                                                     len(text))))
        self.edit.setTextCursor(cursor)
        self.edit.setFocus()

    def _jump_to_item(self, item: QListWidgetItem) -> None:
        line, col = item.data(Qt.ItemDataRole.UserRole)
        self.jump_to(line, col)

    # -- running --------------------------------------------------------------------

    def apply(self) -> bool:
        """Swap the running program for this text; refused while it has errors."""
        self.check()
        if any(d.is_error for d in self._diagnostics):
            return False
        source = str(self.path) if self.path else "<editor>"
        diagnostics = self.host.apply_rules(self.level, self.text, source)
        errors = [d for d in diagnostics if d.is_error]
        if errors:
            self.status.setText("not applied: " + errors[0].message)
            return False
        self.status.setText(f"applied: the {self.level} level runs this text from the next "
                            "tick")
        self.applied.emit(self.level)
        return True

    def show_fired(self, level: str | None, fired: str | None) -> None:
        """Colour the line of the rule that fired on the last tick (if it is this level's)."""
        line = None
        if level == self.level and fired is not None and fired.isdigit():
            line = self._line_of_rule(int(fired))
        if line != self._fired_line:
            self._fired_line = line
            self._update_selections()

    @property
    def fired_line(self) -> int | None:
        return self._fired_line

    def _line_of_rule(self, number: int) -> int | None:
        for index, line in enumerate(self.text.split("\n")):
            match = _RULE_START.match(line)
            if match and int(match.group(1)) == number:
                return index + 1
        return None

    # -- files ----------------------------------------------------------------------

    def _ask_open(self) -> None:
        start = str(self.path.parent if self.path else examples_dir() / "rules")
        name, _ = QFileDialog.getOpenFileName(
            self, "Open rules", start, "Controllers (*.rules *.fcl);;Rule files (*.rules);;"
            "Fuzzy controllers (*.fcl);;All files (*)")
        if name and self._may_discard():
            self.open_file(Path(name))

    def save(self) -> bool:
        """Save to the file shown (a file shipped with ExmoR is saved under a new name)."""
        if self.path is None or is_shipped(self.path):
            return self._ask_save_as()
        return self.save_to(self.path)

    def _ask_save_as(self) -> bool:
        start = str(self.path.parent if self.path and not is_shipped(self.path)
                    else Path.home())
        name, _ = QFileDialog.getSaveFileName(self, "Save rules as", start,
                                              "Rule files (*.rules)")
        return bool(name) and self.save_to(Path(name))

    def save_to(self, path: Path) -> bool:
        """Write the text atomically; the editor then shows that file."""
        try:
            write_text_atomically(path, self.text)
        except OSError as exc:
            QMessageBox.warning(self, "Cannot save", f"{path}: {exc.strerror or exc}")
            return False
        self.path = path
        self._saved_text = self.text
        self._update_title()
        self.status.setText(f"saved {path}")
        return True

    def revert(self) -> None:
        """Back to the file as it is on disk."""
        if self.path is not None:
            self.open_file(self.path)

    def _may_discard(self) -> bool:
        if not self.modified:
            return True
        answer = QMessageBox.question(self, "Discard changes?",
                                      "The rules have changes that are not saved. "
                                      "Discard them?")
        return answer == QMessageBox.StandardButton.Yes

    # -- host events ----------------------------------------------------------------

    def _session_changed(self) -> None:
        """A new session: follow the level chosen (goal rules for the goal level, else the
        avoid rules), unless the text shown has changes of the user's."""
        self._fill_levels()
        level = self.host.experiment.level
        if level != self._shown_for and not self.modified:
            self._shown_for = level
            self.show_level(self._default_level())
            return
        self._shown_for = level
        self.check()

    def _rules_changed(self, level: str) -> None:
        self._fill_levels()
        if level == self.level:
            self.show_level(level)

    def _names_changed(self) -> None:
        self.highlighter.set_names(self.host.options.names)
        self.check()
