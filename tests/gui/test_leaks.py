"""Opening and closing the window and its dialogs again and again leaves nothing behind:
no widgets, no window objects, no control-loop threads, no open files."""

from __future__ import annotations

import gc
import os
import threading
import weakref

import pytest
from PySide6.QtCore import QCoreApplication, QEvent, QTimer
from PySide6.QtWidgets import QApplication, QDialog

from tests.gui.conftest import WAIT_MS

pytestmark = pytest.mark.gui


def _settle() -> None:
    """Let Qt delete what was scheduled for deletion, then collect Python's cycles."""
    for _ in range(3):
        QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
        QCoreApplication.processEvents()
        gc.collect()


def _open_files() -> int:
    return len(os.listdir("/proc/self/fd")) if os.path.isdir("/proc/self/fd") else 0


def _loop_threads() -> int:
    return sum(t.name == "exmor-control-loop" and t.is_alive() for t in threading.enumerate())


def _close_soon(kind: type) -> None:
    """Close the modal dialog of this kind once it is open (as a user pressing Cancel)."""
    def close() -> None:
        for widget in QApplication.topLevelWidgets():
            if isinstance(widget, kind) and widget.isVisible():
                widget.reject()
                return
        QTimer.singleShot(20, close)
    QTimer.singleShot(20, close)


def _one_window_life(qtbot, options_path, runs_dir) -> weakref.ref:
    from exmor.gui.connect_dialog import ConnectDialog
    from exmor.gui.host import SessionHost
    from exmor.gui.main_window import MainWindow
    from exmor.gui.options_dialog import OptionsDialog

    host = SessionHost(options_path, runs_dir=runs_dir)
    window = MainWindow(host)
    window.show()
    host.set_rate(None)
    assert host.connect_twin(None)
    assert host.set_mapping("elfes")
    host.start()
    qtbot.waitUntil(lambda: host.session.ticks >= 20, timeout=WAIT_MS)
    window.frame()
    _close_soon(OptionsDialog)
    window.ask_options()
    _close_soon(ConnectDialog)
    window.ask_connect()
    host.reset()  # a second session in the same window
    host.start()
    qtbot.waitUntil(lambda: host.session.ticks >= 5, timeout=WAIT_MS)
    window.close()
    window.deleteLater()
    host.deleteLater()
    ref = weakref.ref(window)
    del window, host
    return ref


def test_opening_and_closing_the_window_leaks_nothing(qtbot, options_path, runs_dir):
    _one_window_life(qtbot, options_path, runs_dir)  # the first one warms Qt's caches
    _settle()
    widgets, files = len(QApplication.allWidgets()), _open_files()
    refs = [_one_window_life(qtbot, options_path, runs_dir) for _ in range(4)]
    _settle()
    assert all(ref() is None for ref in refs), "a closed window was kept alive"
    assert not [w for w in QApplication.allWidgets() if isinstance(w, QDialog)]
    assert len(QApplication.allWidgets()) <= widgets
    assert _loop_threads() == 0
    assert _open_files() <= files  # links, twins and run logs were all closed


def test_dialogs_opened_again_and_again_do_not_pile_up_under_the_window(qtbot, window):
    from exmor.gui.connect_dialog import ConnectDialog
    from exmor.gui.options_dialog import OptionsDialog

    for _ in range(3):
        _close_soon(OptionsDialog)
        window.ask_options()
        _close_soon(ConnectDialog)
        window.ask_connect()
    _settle()
    assert window.findChildren(QDialog) == []


def test_sessions_replaced_in_one_window_are_freed(qtbot, window, host):
    _settle()
    widgets = len(QApplication.allWidgets())
    refs = []
    for i in range(4):
        host.start()
        qtbot.waitUntil(lambda: host.session.ticks >= 10, timeout=WAIT_MS)
        window.frame()
        refs.append((weakref.ref(host.session), weakref.ref(host.runner)))
        host.stop()
        qtbot.waitUntil(lambda: host.session.result is not None, timeout=WAIT_MS)
        assert host.reset() if i % 2 else host.set_mapping("elfes" if i == 0 else None)
    window.frame()
    _settle()
    assert all(s() is None and r() is None for s, r in refs), "an old session was kept"
    assert _loop_threads() <= 1
    assert len(QApplication.allWidgets()) <= widgets
