"""No edit is lost without the user's word: the texts in no file, kept per level while
another is shown and beside the options file (`autosave`), offered back after a crash, and
asked about (Save / Discard / Cancel) before anything drops one (`UnsavedRules`, a part of
`RuleEditor`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from exmor.gui.autosave import AutosaveError, UnsavedEdit
from exmor.gui.resources import is_shipped
from exmor.gui.rule_files import disk_text
from exmor.gui.unsaved import Button, ask_save

EDITABLE_LEVELS = ("avoid", "goal", "forward")


@dataclass
class TextBuffer:
    """A level's text while another level is shown."""

    text: str
    path: Path | None
    saved_text: str  # what its file holds ("" for no file): the text is modified if not this


class UnsavedRules:
    """The keeping of unsaved texts in `RuleEditor`; their state is the editor's."""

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

    def _buffer(self, level: str) -> TextBuffer | None:
        if level == self.level:
            return TextBuffer(self.text, self.path, self._saved_text)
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
        return any(disk_text(path) == text for path in candidates if path is not None)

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
            disk = disk_text(edit.path)
            saved = disk if disk is not None else ""
            if edit.text == saved:
                continue  # saved since: nothing to give back
            back.append(UnsavedEdit(edit.level, edit.text, edit.path))
            self._stash[edit.level] = TextBuffer(edit.text, edit.path, saved)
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

    def _mark_levels(self) -> None:
        """A dot after each level whose text has changes (shown or not)."""
        for index in range(self.level_box.count()):
            level = self.level_box.itemData(index)
            dot = " •" if self._buffer_edit(level) is not None else ""
            self.level_box.setItemText(index, f"{level}{dot}")
