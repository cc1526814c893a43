"""Screenshots of the window as a user sees it (docs/gui.md shows them).

Every run grabs them into a temporary folder (so a screen that cannot be drawn fails);
with EXMOR_SCREENSHOTS=DIR they are written to DIR instead, which is how
docs/images/*.png are made:

    EXMOR_SCREENSHOTS=docs/images QT_QPA_PLATFORM=offscreen \\
        python -m pytest tests/gui/test_screenshots.py
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from PySide6.QtGui import QTextCursor

from exmor.gui.options_dialog import OptionsDialog
from exmor.session.options import default_options_path
from exmor.session.session import State
from tests.gui.conftest import RULES, WAIT_MS, WORLDS

pytestmark = pytest.mark.gui


@pytest.fixture
def shots(tmp_path) -> Path:
    folder = Path(os.environ.get("EXMOR_SCREENSHOTS") or tmp_path)
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def save(widget, path: Path) -> None:
    image = widget.grab()
    assert not image.isNull() and image.width() > 100
    assert image.save(str(path)), path


def test_main_window(qtbot, window, host, shots):
    host.connect_twin(WORLDS / "several_obstacles.toml")
    host.set_level("goal")
    host.set_goal(host.goal.__class__(330.0, -300.0, -90.0))
    window.editor.show_level("goal")
    host.start()
    qtbot.waitUntil(lambda: host.session.ticks > 70, timeout=WAIT_MS)
    host.pause()
    qtbot.waitUntil(lambda: window.status.state.text() == "paused", timeout=WAIT_MS)
    window.frame()
    save(window, shots / "main_window.png")
    assert host.state() is State.PAUSED


def test_option_dialog(qtbot, host, shots):
    dialog = OptionsDialog(host)
    qtbot.addWidget(dialog)
    # the docs show where a user's file goes, not the test's temporary folder
    dialog.file_label.setText(f"saved to {default_options_path()}")
    dialog.show()
    dialog.names.set_value("ir", "close", "45")
    dialog.names.set_value("ir", "near", "-3")
    qtbot.waitExposed(dialog)
    save(dialog, shots / "options_named_values.png")
    dialog.tabs.setCurrentIndex(1)
    dialog.field("motor.speed_limit").set_text("300")
    save(dialog, shots / "options_motor.png")


def test_editor_with_an_error(qtbot, window, host, shots):
    editor = window.editor
    editor.open_file(RULES / "fig8a_move_while_turning.rules")
    editor.show_level("goal")
    editor.open_file(RULES / "fig8a_move_while_turning.rules")
    text = editor.text.replace("alpha>pos_small; v=slow", "alpha=>pos_smal; v=slow")
    editor.edit.setPlainText(text)
    editor.edit.moveCursor(QTextCursor.MoveOperation.End)
    qtbot.waitUntil(lambda: any(d.is_error for d in editor.diagnostics), timeout=WAIT_MS)
    window.rules_dock.raise_()
    save(window.rules_dock, shots / "rule_editor_error.png")
