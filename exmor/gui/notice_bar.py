"""The frame the window's bars above the map share: words that wrap, buttons on the right.

The link, outcome and stall bars each say one thing in plain words; they differ in what
they say, when, and which buttons they offer, not in how they look.
"""

from __future__ import annotations

import html

from PySide6.QtWidgets import QFrame, QHBoxLayout, QLabel, QPushButton, QWidget


class NoticeBar(QFrame):
    """A hidden bar with a word-wrapped `text` and a `dismiss` button after `buttons`."""

    def __init__(self, name: str, background: str, border: str,
                 buttons: tuple[QPushButton, ...] = (), parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName(name)
        self.colour(background, border)
        self.text = QLabel()
        self.text.setWordWrap(True)
        self.dismiss = QPushButton("Dismiss")
        row = QHBoxLayout(self)
        row.setContentsMargins(8, 4, 8, 4)
        row.addWidget(self.text, 1)
        for button in (*buttons, self.dismiss):
            row.addWidget(button)
        self.hide()

    def colour(self, background: str, border: str) -> None:
        self.setStyleSheet(f"#{self.objectName()} {{ background: {background}; "
                           f"border: 1px solid {border}; }}")


def escape_html(text: str) -> str:
    """Plain words for a rich-text label (quotes need no escape outside attributes)."""
    return html.escape(text, quote=False)
