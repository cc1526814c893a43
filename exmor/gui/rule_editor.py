"""The rule editor: a level's decision tree, checked as you type, applied while it runs.

The text is checked by the core's compiler a moment after each change (the same check as
`exmor check`, for the level being edited and with the current named values); every
problem is underlined at its line and column and listed below, and a click on the list
jumps there. Apply hands the text to the host, which swaps the running program between two
ticks; Apply is disabled while the text has errors, and the core refuses a broken text
anyway. The rule that fired on the last tick gets a coloured line, but only while the
text shown is the program that runs (the same rules; comments and spacing may differ).

No edit is lost without the user's word: each level keeps its own text while another is
shown, every text that is in no file is kept beside the options file (`autosave`) a
moment after each change, and whatever would drop one asks Save / Discard / Cancel first.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtGui import QFont
from PySide6.QtWidgets import (QComboBox, QHBoxLayout, QLabel, QListWidget, QPlainTextEdit,
                               QPushButton, QSizePolicy, QSplitter, QToolButton, QVBoxLayout,
                               QWidget)

from exmor.gui.autosave import Autosave, autosave_path
from exmor.gui.highlighter import ControllerHighlighter
from exmor.gui.host import SessionHost
from exmor.gui.resources import is_shipped
from exmor.gui.rule_files import RuleFiles
from exmor.gui.rule_keeping import EDITABLE_LEVELS, TextBuffer, UnsavedRules
from exmor.gui.rule_marks import FIRED_COLOUR, RuleMarks
from exmor.gui.unsaved import RestoredBar
from exmor.language import Diagnostic, read_controller_text
from exmor.language_registry import language_of
from exmor.rules import Program

__all__ = ["CHECK_DELAY_MS", "EDITABLE_LEVELS", "FIRED_COLOUR", "RuleEditor"]

CHECK_DELAY_MS = 300
"""Typing pauses this long before the text is checked."""


class RuleEditor(RuleFiles, UnsavedRules, RuleMarks, QWidget):
    """Edits the rules of one movement level (avoid, goal, or forward with a rule file).

    Its parts: the files (rule_files.py), the texts in no file (rule_keeping.py), the
    problems and the fired line drawn on the text (rule_marks.py)."""

    applied = Signal(str)  # the level whose program was swapped

    def __init__(self, host: SessionHost, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.host = host
        self.level = "avoid"
        self.path: Path | None = None
        self._saved_text = ""
        self._diagnostics: list[Diagnostic] = []
        self._fired_line: int | None = None
        self._program: Program | None = None  # the text's program at the last check
        self._last_fired: tuple[str | None, str | None] = (None, None)
        self._same_as_running: tuple[Program, Program, bool] | None = None
        self._stash: dict[str, TextBuffer] = {}  # the other levels' texts with changes
        self.autosave = Autosave(autosave_path(host.options_path)) \
            if host.options_path is not None else None
        self._owns_autosave = False  # only a window that read or wrote it may remove it
        self._restored_levels: list[str] = []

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
        # long comments wrap at the dock's edge instead of being cut there; positions
        # (line:col in the problems and the status bar) count text lines, not screen rows
        self.edit.setLineWrapMode(QPlainTextEdit.LineWrapMode.WidgetWidth)
        self.highlighter = ControllerHighlighter(self.edit.document(), host.options.names)
        self.problems = QListWidget()
        self.problems.setToolTip("click a problem to go there")
        self.problems.setWordWrap(True)
        self.status = QLabel()
        self.status.setWordWrap(True)
        self.restored_bar = RestoredBar()
        self.restored_bar.discard_asked.connect(self.discard_restored)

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
        layout.addWidget(self.restored_bar)
        layout.addWidget(split, 1)
        layout.addWidget(self.status)

        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(CHECK_DELAY_MS)
        self._timer.timeout.connect(self.check)
        self.edit.textChanged.connect(self._timer.start)
        self.edit.textChanged.connect(self._update_title)
        self.edit.textChanged.connect(self._text_changed)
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
            if level == "forward" and self.host.rules_path("forward") is None \
                    and self.level != "forward" and "forward" not in self._stash:
                continue  # forward without rules drives straight: nothing to edit
            self.level_box.addItem(level, level)
        index = self.level_box.findData(self.level)
        self.level_box.setCurrentIndex(max(index, 0))
        self._mark_levels()

    def show_level(self, level: str) -> None:
        """Show a level's rules: the text with changes left there when another level was
        shown, else the text it runs (the text applied last, else its file). The level
        shown now keeps its changes (ask `may_discard` first to replace them)."""
        if level != self.level and self.modified:
            self._stash[self.level] = TextBuffer(self.text, self.path, self._saved_text)
        same = level == self.level
        self.level = level
        index = self.level_box.findData(level)
        if index >= 0:
            self.level_box.setCurrentIndex(index)
        if same and self.modified:
            return
        kept = self._stash.pop(level, None)
        if kept is not None:
            self._load(kept.text, kept.path, saved=kept.saved_text)
            return
        self._show_running(level)

    def _show_running(self, level: str) -> None:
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
        text, problems = read_controller_text(path)
        if text is None:
            self.status.setText("; ".join(d.render() for d in problems))
            return False
        self._load(text, Path(path), saved=text)
        return True

    def _load(self, text: str, path: Path | None, *, saved: str | None) -> None:
        self.path = path
        self.edit.setPlainText(text)
        if saved is None and path is not None:  # an applied text: compare with its file
            disk, _ = read_controller_text(path)
            saved = disk if disk is not None else ""
        self._saved_text = text if saved is None else saved
        self._fired_line = None
        self._update_title()
        self.check()
        self._mark_levels()

    def _update_title(self) -> None:
        name = self.path.name if self.path else "(no file)"
        where = " (shipped with ExmoR)" if self.path and is_shipped(self.path) else ""
        star = " •modified" if self.modified else ""
        self.file_label.setText(f"{name}{where}{star}")
        self.file_label.setToolTip(str(self.path) if self.path else "")
        self.highlighter.set_language(language_of(self.path))
        self.revert_button.setEnabled(self.path is not None and self.modified)
        index = self.level_box.findData(self.level)
        if index >= 0:  # the level's dot follows the typing
            self.level_box.setItemText(index, f"{self.level}{' •' * self.modified}")

    # -- checking -------------------------------------------------------------------

    def check(self) -> list[Diagnostic]:
        """Check the text for the level now (the debounce timer calls this)."""
        self._timer.stop()
        source = str(self.path) if self.path else "<editor>"
        options = self.host.options
        # beyond-limit warnings by the speed limit and wheel base the robot runs with
        result = language_of(source).check(self.text, source, names=options.names,
                                           level=self.level, limits=options.output_limits())
        self._diagnostics = sorted(result.diagnostics, key=lambda d: (d.line, d.col))
        self._program = result.program if isinstance(result.program, Program) else None
        self._fired_line = self._line_fired(*self._last_fired)
        self._show_problems()
        self._update_selections()
        self.keep_unsaved()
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

    # -- running --------------------------------------------------------------------

    def apply(self) -> bool:
        """Swap the running program for this text; refused while it has errors."""
        self.check()
        if any(d.is_error for d in self._diagnostics):
            return False
        source = str(self.path) if self.path else "<editor>"
        controller = self.host.controller(self.level)
        if controller is not None and not language_of(self.path).runs(controller):
            return self._use_as_controller()
        diagnostics = self.host.apply_rules(self.level, self.text, source)
        errors = [d for d in diagnostics if d.is_error]
        if errors:
            self.status.setText("not applied: " + errors[0].message)
            return False
        self.status.setText(f"applied: the {self.level} level runs this text from the next "
                            "tick")
        self.applied.emit(self.level)
        self.keep_unsaved()
        return True

    def _use_as_controller(self) -> bool:
        """The text is of the other kind than the level runs (a fuzzy controller for a
        decision tree, or the other way round): the core builds that kind from its file,
        so the file is made the level's controller; it must be saved first."""
        kind = language_of(self.path).noun
        if self.path is None or self.modified:
            self.status.setText(f"not applied: the {self.level} level runs another kind of "
                                f"controller; save this {kind} first (Save), then Apply makes "
                                "it the level's controller")
            return False
        outcome = self.host.set_rules_file(self.level, self.path)
        if outcome:
            message = outcome if isinstance(outcome, str) else \
                "; ".join(d.render() for d in outcome if d.is_error)
            self.status.setText(f"not applied: {message}")
            return False
        self.status.setText(f"{self.path.name} is now the {self.level} level's controller")
        self.applied.emit(self.level)
        return True

    def show_fired(self, level: str | None, fired: str | None) -> None:
        """Colour the line of the rule that fired on the last tick: only when it is this
        level's and the text shown is the program that runs, so that a rule number never
        lights a line of another file or of a text not applied."""
        self._last_fired = (level, fired)
        line = self._line_fired(level, fired)
        if line != self._fired_line:
            self._fired_line = line
            self._update_selections()

    @property
    def fired_line(self) -> int | None:
        return self._fired_line

    def _line_fired(self, level: str | None, fired: str | None) -> int | None:
        if level != self.level or fired is None or not fired.isdigit():
            return None
        shown = self._program
        controller = self.host.controller(level)
        running = controller.slot.current if controller is not None else None
        if shown is None or not isinstance(running, Program) or not self._runs(shown, running):
            return None
        number = int(fired)
        if number not in {rule.number for rule in shown.rules}:
            return None
        return shown.rule(number).span.line or None

    def _runs(self, shown: Program, running: Program) -> bool:
        """Whether the text shown means the running program (compared once per pair)."""
        cached = self._same_as_running  # holds the programs: their ids cannot be reused
        if cached is None or cached[0] is not shown or cached[1] is not running:
            cached = self._same_as_running = (shown, running, shown.rules == running.rules)
        return cached[2]

    def _text_changed(self) -> None:
        """The text no longer is the program checked last: no fired line until it is
        checked again (a moment later)."""
        self._program = None
        if self._fired_line is not None:
            self._fired_line = None
            self._update_selections()

    def show_file(self, level: str, path: Path) -> bool:
        """Show a rule file in a level's editor (e.g. one too broken to run yet), asking
        first if that level's text has changes. False when the user keeps them."""
        self.show_level(level)
        if self.modified and self.path is not None and self.path.resolve() == Path(path).resolve():
            return True  # the user's changes of that very file (e.g. offered back) stay
        if not self.may_discard(level, f"showing {path.name}"):
            return False
        return self.open_file(path)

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
        """A level got another controller file: show it, unless the user keeps changes
        of that level's text (asked)."""
        self._fill_levels()
        path = self.host.rules_path(level)
        name = path.name if path is not None else "no rules"
        if not self.may_discard(level, f"showing {name}, the {level} level's new "
                                 "controller"):
            self.status.setText(f"the {level} level now runs {name}; your changes stay in "
                                "the editor, unsaved")
            return
        if level == self.level:
            if level == "forward" and path is None:  # no rules to show: back to avoid/goal
                self.show_level(self._default_level())
            else:
                self.show_level(level)
        self._fill_levels()

    def _names_changed(self) -> None:
        self.highlighter.set_names(self.host.options.names)
        self.check()
