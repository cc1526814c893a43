"""Pictures need no screen: without a display, Qt draws offscreen."""

from __future__ import annotations

import os


def headless_if_no_display() -> None:
    """Choose Qt's offscreen platform when there is no X or Wayland display (call it before
    the QApplication is made; an explicit QT_QPA_PLATFORM is left alone)."""
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
