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

from dataclasses import dataclass
from pathlib import Path

from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtGui import QColor, QFont, QTextCharFormat, QTextCursor, QTextFormat
from PySide6.QtWidgets import (QComboBox, QFileDialog, QHBoxLayout, QLabel, QListWidget,
                               QListWidgetItem, QMessageBox, QPlainTextEdit, QPushButton,
                               QSizePolicy, QSplitter, QTextEdit, QToolButton, QVBoxLayout,
                               QWidget)

from exmor.atomic import write_text_atomically
from exmor.gui.autosave import Autosave, AutosaveError, UnsavedEdit, autosave_path
from exmor.gui.highlighter import ControllerHighlighter, utf16_offset
from exmor.gui.host import SessionHost
from exmor.gui.resources import examples_dir, is_shipped
from exmor.gui.unsaved import Button, RestoredBar, ask_save
from exmor.language import Diagnostic, read_controller_text
from exmor.languages import language_of, open_filters
from exmor.rules import Program

CHECK_DELAY_MS = 300
"""Typing pauses this long before the text is checked."""

FIRED_COLOUR = QColor(255, 236, 150)
EDITABLE_LEVELS = ("avoid", "goal", "forward")


@dataclass
class _Buffer:
    """A level's text while another level is shown."""

    text: str
    path: Path | None
    saved_text: str  # what its file holds ("" for no file): the text is modified if not this


def _disk_text(path: Path | None) -> str | None:
    if path is None:
        return None
    text, _ = read_controller_text(path)
    return text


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
        self._program: Program | None = None  # the text's program at the last check
        self._last_fired: tuple[str | None, str | None] = (None, None)
        self._same_as_running: tuple[Program, Program, bool] | None = None
        self._stash: dict[str, _Buffer] = {}  # the other levels' texts with changes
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
            self._stash[self.level] = _Buffer(self.text, self.path, self._saved_text)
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

    # -- files ----------------------------------------------------------------------

    def _ask_open(self) -> None:
        start = str(self.path.parent if self.path else examples_dir() / "rules")
        name, _ = QFileDialog.getOpenFileName(
            self, "Open rules", start, open_filters())
        if name and self.may_discard(doing=f"opening {Path(name).name}"):
            self.open_file(Path(name))

    def save(self) -> bool:
        """Save to the file shown (a file shipped with ExmoR is saved under a new name)."""
        if self.path is None or is_shipped(self.path):
            return self._ask_save_as()
        return self.save_to(self.path)

    def _ask_save_as(self) -> bool:
        target = self._ask_file_name(self.level, self.path)
        return target is not None and self.save_to(target)

    def _ask_file_name(self, level: str, path: Path | None) -> Path | None:
        """Where to save a level's text; None when the user cancels."""
        folder = path.parent if path is not None and not is_shipped(path) else Path.home()
        start = folder / path.name if path is not None else folder
        pattern = language_of(path).file_filter
        name, _ = QFileDialog.getSaveFileName(self, f"Save the {level} rules as", str(start),
                                              pattern)
        return Path(name) if name else None

    def save_to(self, path: Path) -> bool:
        """Write the text atomically; the editor then shows that file."""
        opened = self._saved_text if path == self.path else None
        if not self._write(path, self.text, opened=opened):
            return False
        self._saved(self.level, self.text, path)
        self.status.setText(f"saved {path}")
        return True

    def _write(self, path: Path, text: str, *, opened: str | None = None) -> bool:
        """Write `text` to `path`; `opened` is the file's text when the editor read it:
        should the file hold something else now (changed by another program since), the
        user is asked before that is overwritten."""
        disk = _disk_text(path) if opened is not None else None
        if disk is not None and disk not in (opened, text):
            answer = QMessageBox.question(
                self, "The file changed on disk",
                f"{path} was changed by another program since the editor read it. "
                "Overwrite those changes with the editor's text?",
                Button.Yes | Button.No, Button.No)
            if answer != Button.Yes:
                self.status.setText(f"not saved: {path.name} changed on disk (Save as… "
                                    "keeps both)")
                return False
        try:
            write_text_atomically(path, text)
        except OSError as exc:
            QMessageBox.warning(self, "Cannot save", f"{path}: {exc.strerror or exc}")
            return False
        return True

    def _saved(self, level: str, text: str, path: Path) -> None:
        """`text` of `level` now is in `path`: whatever held it is no longer unsaved."""
        if level == self.level and self.text == text:
            self.path = path
            self._saved_text = text
            self._update_title()
        kept = self._stash.get(level)
        if kept is not None and kept.text == text:
            del self._stash[level]  # nothing left to keep: the level shows what it runs
        applied = self.host.choices.applied.get(level)
        if applied is not None and applied[0] == text:
            self.host.choices.applied[level] = (text, str(path))  # the bundle names it
        self._mark_levels()
        self.keep_unsaved()

    def revert(self) -> None:
        """Back to the file as it is on disk."""
        if self.path is not None:
            self.open_file(self.path)

    # -- texts in no file -------------------------------------------------------------

    def unsaved_edits(self) -> list[UnsavedEdit]:
        """Every text that would be lost if the window closed now: the levels' texts with
        changes, and texts applied (running) that are in no file as they are."""
        edits = []
        for level in EDITABLE_LEVELS:
            applied = self.host.choices.applied.get(level)
            edit = self._buffer_edit(level)
            if edit is not None:
                edits.append(edit)
            elif applied is not None and not self._applied_is_saved(level, *applied):
                text, source = applied
                edits.append(UnsavedEdit(level, text, None if source.startswith("<")
                                         else Path(source), applied=True))
        return edits

    def _buffer(self, level: str) -> _Buffer | None:
        if level == self.level:
            return _Buffer(self.text, self.path, self._saved_text)
        return self._stash.get(level)

    def _buffer_edit(self, level: str) -> UnsavedEdit | None:
        """The level's text in the editor, if it has changes (shown or not)."""
        buffer = self._buffer(level)
        if buffer is None or buffer.text == buffer.saved_text:
            return None
        applied = self.host.choices.applied.get(level)
        return UnsavedEdit(level, buffer.text, buffer.path,
                           applied=applied is not None and applied[0] == buffer.text)

    def _applied_is_saved(self, level: str, text: str, source: str) -> bool:
        buffer = self._buffer(level)
        if buffer is not None and buffer.saved_text == text and buffer.path is not None:
            return True
        candidates = {None if source.startswith("<") else Path(source),
                      buffer.path if buffer is not None else None}
        return any(_disk_text(path) == text for path in candidates if path is not None)

    def save_edits(self, edits: list[UnsavedEdit]) -> bool:
        """Write each text to its file (asking where for a new or shipped one); False when
        the user cancels a name or a file cannot be written (the rest stays unsaved)."""
        for edit in edits:
            target = edit.path if edit.path is not None and not is_shipped(edit.path) \
                else self._ask_file_name(edit.level, edit.path)
            buffer = self._buffer(edit.level)
            opened = buffer.saved_text if buffer is not None and buffer.path == target \
                and buffer.text == edit.text else None
            if target is None or not self._write(target, edit.text, opened=opened):
                return False
            self._saved(edit.level, edit.text, target)
        return True

    def may_discard(self, level: str | None = None, doing: str = "going on") -> bool:
        """Before something replaces a level's text in the editor: Save, Discard or
        Cancel when it has changes (False: keep them, do nothing)."""
        level = level or self.level
        edit = self._buffer_edit(level)
        if edit is None:
            return True
        answer = ask_save(self, [edit], doing)
        if answer == Button.Save:
            return self.save_edits([edit])
        if answer == Button.Discard:
            self._drop(level)
            return True
        return False

    def _drop(self, level: str) -> None:
        self._stash.pop(level, None)
        if level == self.level:
            self._show_running(level)
        self._mark_levels()
        self.keep_unsaved()

    def may_close(self) -> bool:
        """The window is closing: Save, Discard or Cancel when texts would be lost. True
        when it may close; then nothing is kept beside the options any more."""
        edits = self.unsaved_edits()
        if edits:
            answer = ask_save(self, edits, "closing the window")
            if answer == Button.Cancel or (answer == Button.Save
                                           and not self.save_edits(edits)):
                return False
        self.stop_keeping(keep=False)
        return True

    def stop_keeping(self, *, keep: bool) -> None:
        """The window closes: write the texts in no file a last time (`keep`, e.g. Ctrl-C
        in the terminal: the next window offers them back) or remove them, and write no
        more."""
        self._timer.stop()
        if keep:
            self.keep_unsaved()
        elif self.autosave is not None and self._owns_autosave:
            self.autosave.remove()
        self.autosave = None

    def keep_unsaved(self) -> None:
        """Write the texts in no file beside the options (none left: remove the file)."""
        if self.autosave is None:
            return
        edits = self.unsaved_edits()
        if not edits and not self._owns_autosave:
            return  # an earlier window's edits, not offered yet: leave them
        try:
            self.autosave.write(edits)
        except OSError as exc:
            self.status.setText(f"cannot keep the unsaved rules in {self.autosave.path} "
                                f"({exc.strerror or exc}): save them yourself")
            return
        self._owns_autosave = True

    def restore_unsaved(self) -> list[UnsavedEdit]:
        """Offer back the texts an earlier window left unsaved: each in its level's
        editor (not applied), with a bar saying where they came from. Returns them."""
        if self.autosave is None:
            return []
        try:
            restored = self.autosave.read()
        except AutosaveError as exc:
            aside = self.autosave.path.with_suffix(".damaged.json")
            try:
                self.autosave.path.replace(aside)
            except OSError:
                aside = self.autosave.path
            self.status.setText(f"{exc}; moved to {aside}")
            self._owns_autosave = True
            return []
        self._owns_autosave = True
        back = []
        for edit in restored.edits if restored is not None else []:
            if edit.level not in EDITABLE_LEVELS or edit.level in {e.level for e in back}:
                continue
            disk = _disk_text(edit.path)
            saved = disk if disk is not None else ""
            if edit.text == saved:
                continue  # saved since: nothing to give back
            back.append(UnsavedEdit(edit.level, edit.text, edit.path))
            self._stash[edit.level] = _Buffer(edit.text, edit.path, saved)
        self._restored_levels = [edit.level for edit in back]
        if back:
            self._fill_levels()
            self.show_level(back[0].level)
            self.restored_bar.show_restored(restored, back, str(self.autosave.path))
        self._mark_levels()
        self.keep_unsaved()
        return back

    def discard_restored(self) -> None:
        """The bar's Discard: the restored texts go, the editor shows the files again."""
        for level in self._restored_levels:
            self._stash.pop(level, None)
            if level == self.level:
                self._show_running(level)
        self._restored_levels = []
        self.restored_bar.hide()
        self._mark_levels()
        self.keep_unsaved()
        self.status.setText("discarded the unsaved edits of the last session")

    def show_file(self, level: str, path: Path) -> bool:
        """Show a rule file in a level's editor (e.g. one too broken to run yet), asking
        first if that level's text has changes. False when the user keeps them."""
        self.show_level(level)
        if self.modified and self.path is not None and self.path.resolve() == Path(path).resolve():
            return True  # the user's changes of that very file (e.g. offered back) stay
        if not self.may_discard(level, f"showing {path.name}"):
            return False
        return self.open_file(path)

    def _mark_levels(self) -> None:
        """A dot after each level whose text has changes (shown or not)."""
        for index in range(self.level_box.count()):
            level = self.level_box.itemData(index)
            dot = " •" if self._buffer_edit(level) is not None else ""
            self.level_box.setItemText(index, f"{level}{dot}")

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
