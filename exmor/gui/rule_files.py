"""The rule editor's files: open, save (atomically, asking before it overwrites a file
another program changed since), save as, revert (`RuleFiles`, a part of `RuleEditor`)."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtWidgets import QFileDialog, QMessageBox

from exmor.atomic import write_text_atomically
from exmor.gui.resources import examples_dir, is_shipped
from exmor.gui.unsaved import Button
from exmor.language import read_controller_text
from exmor.language_registry import language_of, open_filters


def disk_text(path: Path | None) -> str | None:
    """What the file holds now (None for no file, or one that cannot be read)."""
    if path is None:
        return None
    text, _ = read_controller_text(path)
    return text


class RuleFiles:
    """The file actions of `RuleEditor`; their state is the editor's."""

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
        disk = disk_text(path) if opened is not None else None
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
