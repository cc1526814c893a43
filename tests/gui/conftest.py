"""GUI fixtures: the window on the twin, offscreen, at "as fast as possible".

QT_QPA_PLATFORM is set before anything imports Qt, so the tests run without a display.
Each test gets its own options file and runs folder in a temporary folder: nothing is
written to the user's config or state folders.
"""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

from tests.conftest import ROOT  # noqa: E402

WORLDS = ROOT / "examples" / "worlds"
RULES = ROOT / "examples" / "rules"
WAIT_MS = 10_000
"""Longest wait for something the loop should do within a few ticks."""


@pytest.fixture
def options_path(tmp_path: Path) -> Path:
    return tmp_path / "config" / "options.toml"


@pytest.fixture(autouse=True)
def _private_state_folder(tmp_path: Path, monkeypatch) -> None:
    """The program's own runs folder (`exmor gui`) lands in the test's folder."""
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))


@pytest.fixture
def runs_dir(tmp_path: Path) -> Path:
    return tmp_path / "runs"


@pytest.fixture
def host(qtbot, options_path, runs_dir):
    """A host on the twin (built-in box), as fast as possible, logging every run to
    `runs_dir`, closed at the end."""
    from exmor.gui.host import SessionHost

    host = SessionHost(options_path, runs_dir=runs_dir)
    host.set_rate(None)
    assert host.connect_twin(None)
    yield host
    host.close()


@pytest.fixture
def window(qtbot, host):
    """The main window on that host, shown offscreen."""
    from exmor.gui.main_window import MainWindow

    window = MainWindow(host)
    # a test's edits left in the editor must not stop the test at the closing question
    qtbot.addWidget(window, before_close_func=MainWindow.close_keeping_edits)
    window.show()
    qtbot.waitExposed(window)
    yield window
    window.close()


def ticks(host) -> int:
    return host.session.ticks if host.session is not None else 0


def run_until(qtbot, host, n: int) -> None:
    """Start (or resume) and wait until the run has made `n` more ticks."""
    target = ticks(host) + n
    host.start()
    qtbot.waitUntil(lambda: ticks(host) >= target, timeout=WAIT_MS)


@pytest.fixture(autouse=True)
def collect_garbage_on_the_gui_thread():
    """Qt objects must not be destroyed by a collection that happens to run on the loop's
    thread: during a GUI test, collect only here, on the main thread (as the window does
    with exmor.gui.gc_guard).

    With collection off during the test, everything the test made is still in the young
    generations, so collecting those (generation 1) finds the test's garbage. A full
    collection also walks everything older, the whole worker's heap: about 0.2 s a test
    late in the suite, 30 s of a run; it runs once per module instead (below)."""
    import gc

    enabled = gc.isenabled()
    gc.disable()
    yield
    gc.collect(1)
    if enabled:
        gc.enable()


@pytest.fixture(autouse=True, scope="module")
def collect_all_garbage_after_each_module():
    """What the young collections left (a cycle through an older object) is collected
    here, on the main thread, before any other module's test runs."""
    import gc

    yield
    gc.collect()


@pytest.fixture(autouse=True)
def message_boxes_fail_the_test(monkeypatch):
    """A modal message box waits for a click nobody gives offscreen: the test would hang
    until CI's time runs out. Unless a test expects one (and patches it itself), showing
    one fails the test at once, with the box's text."""
    from PySide6.QtWidgets import QMessageBox

    def unexpected(kind: str):
        def show(parent, title, text, *args, **kwargs):
            raise AssertionError(f"unexpected QMessageBox.{kind}: {title}: {text}")
        return staticmethod(show)

    for kind in ("warning", "critical", "information", "question"):
        monkeypatch.setattr(QMessageBox, kind, unexpected(kind))
