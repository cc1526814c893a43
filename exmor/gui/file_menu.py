"""The File menu: connect, worlds and rules (with the shipped examples), the map, the run
log, a screenshot, quit.

Saving the map waits for the map package: the action stays disabled, with a tooltip
saying why, while the session builds no map (`session.map_sink` is None).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QFileDialog, QMenu, QMessageBox

from exmor.session.loop_commands import SaveLog, SaveMap
from exmor.gui.arguments import save_picture
from exmor.gui.levels_panel import CONTROLLED
from exmor.gui.resources import example_files
from exmor.language import declared_level, read_controller_text
from exmor.language_registry import FUZZY, RULES

if TYPE_CHECKING:
    from exmor.gui.main_window import MainWindow

NO_MAP_TIP = ("no map is being built in this session (the map level arrives with the "
              "map package)")


class FileMenu:
    """Builds the menu on the window and keeps the map action's state."""

    def __init__(self, window: MainWindow) -> None:
        self.window = window
        menu = window.menuBar().addMenu("&File")
        menu.setToolTipsVisible(True)
        self.menu = menu
        menu.addAction(window.connect_action)
        open_world = menu.addAction("Open world…")
        open_world.setShortcut(QKeySequence("Ctrl+Shift+O"))
        open_world.triggered.connect(window.ask_world)
        self.worlds = self._examples(menu, "Example worlds", "worlds", "*.toml",
                                     lambda path: window.host.connect_twin(path))
        menu.addSeparator()
        open_rules = menu.addAction("Open rules…")
        open_rules.setShortcut(QKeySequence.StandardKey.Open)
        open_rules.triggered.connect(window.editor._ask_open)
        self.rules = self._examples(menu, "Example rules", "rules", f"*{RULES.suffix}",
                                    self.use_example)
        self.fuzzy = self._examples(menu, "Example fuzzy controllers", "fuzzy",
                                    f"*{FUZZY.suffix}", self.use_example)
        save_rules = menu.addAction("Save rules")
        save_rules.setShortcut(QKeySequence.StandardKey.Save)
        save_rules.triggered.connect(window.editor.save)
        save_as = menu.addAction("Save rules as…")
        save_as.setShortcut(QKeySequence.StandardKey.SaveAs)
        save_as.triggered.connect(window.editor._ask_save_as)
        menu.addSeparator()
        self.save_map = QAction("Save map…", window)
        self.save_map.triggered.connect(self._save_map)
        menu.addAction(self.save_map)
        self.save_log = QAction("Save run log…", window)
        self.save_log.triggered.connect(self._save_log)
        menu.addAction(self.save_log)
        self.export = QAction("Export experiment…", window)
        self.export.setToolTip("one zip with the world, seed, options, controllers, "
                               "calibration, log, map and a summary; `exmor run --from` "
                               "runs it again")
        self.export.triggered.connect(self._export)
        menu.addAction(self.export)
        self.save_screenshot = menu.addAction("Save screenshot…")
        self.save_screenshot.setToolTip("save a picture of the window as it is now (PNG)")
        self.save_screenshot.triggered.connect(self._save_screenshot)
        menu.addSeparator()
        menu.addAction(window.quit_action)
        self.update_map_action()

    def _examples(self, menu: QMenu, title: str, kind: str, pattern: str,
                  use: Callable[[Path], object]) -> QMenu:
        sub = menu.addMenu(title)
        files = example_files(kind, pattern)
        for path in files:
            action = sub.addAction(path.name)
            action.setToolTip(str(path))
            action.triggered.connect(lambda _=False, p=path: use(p))
        sub.setEnabled(bool(files))
        return sub

    def use_example(self, path: Path) -> bool:
        """Put a shipped example to work for the level it names (`level: avoid` in its
        header; else the editor's level) and show it in the editor. False, with the reason
        in the status bar, when it cannot be used."""
        window = self.window
        editor = window.editor
        text, problems = read_controller_text(path)
        if text is None:
            window.status.set_error("; ".join(d.render() for d in problems))
            return False
        level = declared_level(text)
        if level not in CONTROLLED:
            level = editor.level
        if not editor.may_discard(level, f"using {path.name}"):
            return False
        outcome = window.host.set_rules_file(level, path)
        if outcome:
            message = outcome if isinstance(outcome, str) else \
                "; ".join(d.render() for d in outcome if d.is_error)
            window.status.set_error(message)
            return False
        editor.show_level(level)
        window.rules_dock.raise_()
        window.status.showMessage(f"{path.name} is now the {level} level's controller", 8000)
        return True

    def _save_screenshot(self) -> None:
        name, _ = QFileDialog.getSaveFileName(self.window, "Save a screenshot",
                                              "exmor.png", "PNG picture (*.png)")
        if name and not save_picture(self.window, Path(name), "PNG"):
            QMessageBox.warning(self.window, "Save screenshot", f"Cannot write {name}.")

    def update_map_action(self) -> None:
        session = self.window.host.session
        has_map = session is not None and session.map_sink is not None
        self.save_map.setEnabled(has_map)
        self.save_map.setToolTip("save the map as a PNG image" if has_map else NO_MAP_TIP)
        runlog = session.runlog if session is not None else None
        self.save_log.setEnabled(runlog is not None)
        self.save_log.setToolTip(
            f"save this run's log (one CSV row per tick, and a JSON file of the settings "
            f"and result); the window keeps its runs' logs in {runlog.path.parent}"
            if runlog is not None else "this session keeps no log")

    def _export(self) -> None:
        host = self.window.host
        session = host.session
        if session is None or session.result is None:
            QMessageBox.information(self.window, "Export experiment",
                                    "Stop the run first: a bundle holds a finished run.")
            return
        name, _ = QFileDialog.getSaveFileName(self.window, "Export the experiment",
                                              "experiment.zip", "Experiment bundle (*.zip)")
        if not name:
            return
        try:
            saved = host.export_experiment(Path(name))
        except (OSError, ValueError) as exc:
            QMessageBox.warning(self.window, "Export experiment", f"Cannot write {name}: {exc}")
            return
        self.window.status.showMessage(f"exported the experiment to {saved}; "
                                       f"`exmor run --from {saved.name}` runs it again", 10000)

    def _save_log(self) -> None:
        session = self.window.host.session
        if session is None or session.runlog is None:
            return
        name, _ = QFileDialog.getSaveFileName(self.window, "Save the run log",
                                              session.runlog.path.name,
                                              "Run log, CSV with a JSON sidecar (*.csv)")
        if not name:
            return
        try:
            saved = self.window.host.runner.ask(SaveLog(Path(name)))  # between two ticks
        except (OSError, ValueError) as exc:
            QMessageBox.warning(self.window, "Save run log", f"Cannot write {name}: {exc}")
            return
        self.window.status.showMessage(
            f"saved {session.runlog.rows} ticks to {saved} (and {saved.with_suffix('.json').name})",
            8000)

    def _save_map(self) -> None:
        session = self.window.host.session
        if session is None or session.map_sink is None:
            return
        name, _ = QFileDialog.getSaveFileName(
            self.window, "Save the map", "map.png",
            "PNG picture (*.png);;PGM + YAML for ROS map_server (*.pgm);;All arrays (*.npz)")
        if not name:
            return
        try:
            self.window.host.runner.ask(SaveMap(Path(name)))
        except (OSError, ValueError) as exc:
            QMessageBox.warning(self.window, "Save map", f"Cannot write {name}: {exc}")


def build_file_menu(window: MainWindow) -> FileMenu:
    return FileMenu(window)
