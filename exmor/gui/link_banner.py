"""A bar above the map that says, in plain words, that the link failed, and offers to
reconnect.

A cable pulled out or a robot switched off ends the run (the session stops the motors where
the link still allows); the student should read what happened and get the robot back with
one click, not face a traceback or a modal box that blocks the window. The bar also shows
when a connection could not be made at all (a port that is not there), with the same offer.
"""

from __future__ import annotations

from PySide6.QtCore import Signal
from PySide6.QtWidgets import QFrame, QHBoxLayout, QLabel, QPushButton, QWidget


class LinkBanner(QFrame):
    """Hidden until `show_failure`; `reconnect_asked` / `connect_asked` when clicked."""

    reconnect_asked = Signal()
    connect_asked = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("link-banner")
        self.setStyleSheet("#link-banner { background: #fde2e2; border: 1px solid #d08080; }")
        self.text = QLabel()
        self.text.setWordWrap(True)
        self.reconnect = QPushButton("Reconnect")
        self.reconnect.setToolTip("open the same link again (the same port or world) and get "
                                  "ready to start")
        self.reconnect.clicked.connect(self.reconnect_asked)
        self.other = QPushButton("Connect…")
        self.other.setToolTip("choose another port, baud rate or world")
        self.other.clicked.connect(self.connect_asked)
        self.dismiss = QPushButton("Dismiss")
        self.dismiss.clicked.connect(self.hide)
        row = QHBoxLayout(self)
        row.setContentsMargins(8, 4, 8, 4)
        row.addWidget(self.text, 1)
        for button in (self.reconnect, self.other, self.dismiss):
            row.addWidget(button)
        self.hide()

    def show_failure(self, headline: str, detail: str) -> None:
        """Say what failed (`headline`) and why (`detail`, the link's own words)."""
        self.text.setText(f"<b>{_escape(headline)}</b><br>{_escape(detail)}")
        self.show()


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
