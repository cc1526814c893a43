"""What the rule editor draws on its text: each problem underlined and listed (a click on
the list jumps there), and the line of the rule that fired (`RuleMarks`, a part of
`RuleEditor`)."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QTextCharFormat, QTextCursor, QTextFormat
from PySide6.QtWidgets import QListWidgetItem, QTextEdit

from exmor.gui.highlighter import utf16_offset

FIRED_COLOUR = QColor(255, 236, 150)


class RuleMarks:
    """The problem list and the marks in the text of `RuleEditor`; their state is the
    editor's."""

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
