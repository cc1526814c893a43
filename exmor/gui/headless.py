"""Which screen Qt draws on: offscreen for pictures when there is no display, and a plain
message, not Qt's abort, when the window cannot be shown.

Qt without a display (a terminal over SSH) or, under X11, without the system library
libxcb-cursor (Qt 6.5 and later load none of their X11 plugin without it) aborts the
process with "Reinstalling the application may fix this problem", which it does not.
"""

from __future__ import annotations

import ctypes.util
import os
import sys
from collections.abc import Callable, Mapping


def headless_if_no_display() -> None:
    """Choose Qt's offscreen platform when there is no X or Wayland display (call it before
    the QApplication is made; an explicit QT_QPA_PLATFORM is left alone)."""
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


def display_problem(picture: str = "exmor gui --screenshot window.png",
                    environ: Mapping[str, str] = os.environ, platform: str = sys.platform,
                    find_library: Callable[[str], str | None] = ctypes.util.find_library
                    ) -> str | None:
    """Why the window cannot open on this Linux machine, in words with what to do (among
    it `picture`, the command that saves the window without a display); None when it can,
    as far as can be told, or when QT_QPA_PLATFORM chose a platform."""
    if not platform.startswith("linux") or environ.get("QT_QPA_PLATFORM"):
        return None
    if not environ.get("DISPLAY") and not environ.get("WAYLAND_DISPLAY"):
        return ("no display to open the window on (neither DISPLAY nor WAYLAND_DISPLAY is "
                "set: a terminal over SSH, or a machine without a desktop); start ExmoR on "
                "the desktop, run an experiment without the window (exmor run), or save the "
                f"window as a picture ({picture})")
    if not environ.get("WAYLAND_DISPLAY") and find_library("xcb-cursor") is None:
        return ("the window needs the system library libxcb-cursor, which is not installed "
                "(Debian, Ubuntu: sudo apt install libxcb-cursor0; Fedora: sudo dnf install "
                "xcb-util-cursor); exmor run works without it")
    return None
