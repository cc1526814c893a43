"""Without a screen the window says why in plain words, instead of Qt's abort ("Reinstalling
the application may fix this problem"); pictures are still taken offscreen."""

from __future__ import annotations

import os
import subprocess
import sys

from exmor.gui.headless import display_problem
from tests.conftest import ROOT

FOUND = {"xcb-cursor": "libxcb-cursor.so.0"}.get


def no_library(name: str) -> None:
    return None


def test_no_display_is_named_with_what_to_do_instead():
    problem = display_problem(environ={}, platform="linux", find_library=FOUND)
    assert problem is not None and problem.startswith("no display to open the window on")
    assert "exmor run" in problem and "exmor gui --screenshot window.png" in problem


def test_x11_without_libxcb_cursor_names_the_package_to_install():
    problem = display_problem(environ={"DISPLAY": ":0"}, platform="linux",
                              find_library=no_library)
    assert problem is not None and "sudo apt install libxcb-cursor0" in problem
    # Wayland does not need it, and a chosen platform or another system is left to Qt
    for environ, platform in (({"DISPLAY": ":0", "WAYLAND_DISPLAY": "wayland-0"}, "linux"),
                              ({"QT_QPA_PLATFORM": "offscreen"}, "linux"),
                              ({}, "win32"), ({}, "darwin")):
        assert display_problem(environ=environ, platform=platform,
                               find_library=no_library) is None


def test_a_desktop_with_its_library_opens_the_window():
    assert display_problem(environ={"DISPLAY": ":0"}, platform="linux",
                           find_library=FOUND) is None


def without_display() -> dict[str, str]:
    return {k: v for k, v in os.environ.items()
            if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}


def test_exmor_gui_and_replay_without_a_display_exit_1_with_the_reason(tmp_path):
    for command in (["gui"], ["replay", str(tmp_path / "run.csv")]):
        if command[0] == "replay":  # a log to replay, so that only the display is missing
            log = subprocess.run([sys.executable, "-m", "exmor", "run", "--max-time", "1",
                                  "--log", command[1]], cwd=ROOT, capture_output=True,
                                 timeout=60)
            assert log.returncode == 0
        proc = subprocess.run([sys.executable, "-m", "exmor", *command], cwd=ROOT,
                              capture_output=True, text=True, timeout=60,
                              env=without_display())
        assert proc.returncode == 1, proc.stderr  # not Qt's abort (-6)
        assert proc.stderr.startswith(f"exmor {command[0]}: no display to open the window")


def test_a_screenshot_needs_no_display(tmp_path):
    shot = tmp_path / "shot.png"
    proc = subprocess.run([sys.executable, "-m", "exmor", "gui", "--run-for", "0.5",
                           "--options", str(tmp_path / "options.toml"),
                           "--screenshot", str(shot)], cwd=ROOT, capture_output=True,
                          text=True, timeout=120, env=without_display())
    assert proc.returncode == 0, proc.stderr
    assert shot.read_bytes().startswith(b"\x89PNG")
