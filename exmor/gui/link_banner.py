"""A bar above the map that says, in plain words, that the link failed, and offers to
reconnect.

A cable pulled out or a robot switched off ends the run (the session stops the motors where
the link still allows); the student should read what happened and get the robot back with
one click, not face a traceback or a modal box that blocks the window. The bar also shows
when a connection could not be made at all (a port that is not there), with the same offer.
"""

from __future__ import annotations

from PySide6.QtCore import Signal
from PySide6.QtWidgets import QPushButton, QWidget

from exmor.gui.notice_bar import NoticeBar, escape_html


class LinkBanner(NoticeBar):
    """Hidden until `show_failure`; `reconnect_asked` / `connect_asked` when clicked."""

    reconnect_asked = Signal()
    connect_asked = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        reconnect, other = QPushButton("Reconnect"), QPushButton("Connect…")
        super().__init__("link-banner", "#fde2e2", "#d08080", (reconnect, other), parent)
        self.reconnect, self.other = reconnect, other
        self.reconnect.setToolTip("open the same link again (the same port or world) and get "
                                  "ready to start")
        self.other.setToolTip("choose another port, baud rate or world")
        self.reconnect.clicked.connect(self.reconnect_asked)
        self.other.clicked.connect(self.connect_asked)
        self.dismiss.clicked.connect(self.hide)

    def show_failure(self, headline: str, detail: str) -> None:
        """Say what failed (`headline`) and why (`detail`, the link's own words)."""
        self.text.setText(f"<b>{escape_html(headline)}</b><br>{escape_html(detail)}")
        self.show()
