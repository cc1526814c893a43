"""Looking back at a recorded run: `exmor replay LOG.csv`.

The window shows a run log (real robot or twin) as the main window shows a live run: the
map view with the pose, the paths, the grid map and an exploration's sectors as they were at
that moment, and the sensors panel with the readings, the active level and the fired rule.
A time slider and Play/Pause move through the run. All it draws comes from `exmor.session.replay` (no Qt
there): the recorded ticks, and the map rebuilt from the recorded readings.
"""

from __future__ import annotations

import math
from pathlib import Path

from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import (QDockWidget, QHBoxLayout, QLabel, QMainWindow, QPushButton,
                               QSlider, QVBoxLayout, QWidget)

from exmor.khepera.twin.world import WorldError, load_world
from exmor.session.replay import MapReplay, Recording
from exmor.session.session import State
from exmor.gui.headless import headless_if_no_display
from exmor.gui.map_view import MapView
from exmor.gui.runner import Rates, Snapshot
from exmor.gui.sensors_panel import SensorsPanel

PLAY_MS = 50
"""Play advances the slider every 50 ms, by the ticks of `speed` x 50 ms of run time."""


class ReplayWindow(QMainWindow):
    """One recording; `show_index(i)` shows its tick i."""

    def __init__(self, recording: Recording, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.recording = recording
        self.maps = MapReplay(recording)
        self.setWindowTitle(f"ExmoR replay — {recording.path.name}")
        self.resize(1300, 860)
        self.map_view = MapView()
        self.sensors = SensorsPanel()
        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setRange(0, max(0, len(recording.records) - 1))
        self.slider.valueChanged.connect(self.show_index)
        self.play_button = QPushButton("Play")
        self.play_button.setCheckable(True)
        self.play_button.toggled.connect(self._play_toggled)
        self.time_label = QLabel()
        self.time_label.setMinimumWidth(self.time_label.fontMetrics()
                                        .horizontalAdvance("t = 00000.0 s of 00000.0 s") + 8)
        self.speed = 4.0  # run seconds per wall second while playing
        controls = QHBoxLayout()
        controls.addWidget(self.play_button)
        controls.addWidget(self.slider, 1)
        controls.addWidget(self.time_label)
        centre = QWidget()
        column = QVBoxLayout(centre)
        column.addWidget(self.map_view, 1)
        column.addLayout(controls)
        self.setCentralWidget(centre)
        dock = QDockWidget("Sensors", self)
        dock.setWidget(self.sensors)
        self.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock)
        self.status = self.statusBar()
        self.timer = QTimer(self)
        self.timer.setInterval(PLAY_MS)
        self.timer.timeout.connect(self._advance)
        world = self._world()
        start = None
        if world is not None:
            x, y, heading = world.start
            start = (x, y, math.radians(heading))
        self.map_view.set_scene(world, start)
        self.status.showMessage(self._describe(world))
        self.show_index(0)

    def _world(self):
        path = self.recording.world_path
        if path is None:
            return None
        try:
            return load_world(path)
        except (OSError, WorldError):
            return None  # the recording still plays, without its arena

    def _describe(self, world) -> str:
        settings = self.recording.settings
        result = self.recording.result or {}
        where = world.name if world is not None else (settings.get("port") or "a robot")
        ended = f"; it ended: {result.get('message')}" if result.get("message") else ""
        return (f"{len(self.recording.records)} ticks, level {settings.get('level', '?')}, "
                f"on {where}{ended}")

    def show_index(self, index: int) -> None:
        """Draw tick `index` as the live window drew it then."""
        records = self.recording.records
        if not records:
            self.time_label.setText("an empty recording")
            return
        index = min(max(index, 0), len(records) - 1)
        if self.slider.value() != index:
            self.slider.setValue(index)  # comes back here through valueChanged
            return
        record = records[index]
        snapshot = Snapshot(State.FINISHED, index + 1, record,
                            self.recording.path_until(index),
                            self.recording.true_path_until(index), Rates(),
                            self.maps.image_at(index) if self.maps.enabled else None,
                            None, None, index,
                            exploration=self.recording.exploration_at(index))
        self.map_view.set_snapshot(snapshot)
        self.sensors.show_record(record)
        self.time_label.setText(f"t = {record.time:.1f} s of {self.recording.duration:.1f} s")

    def _play_toggled(self, playing: bool) -> None:
        self.play_button.setText("Pause" if playing else "Play")
        if playing and self.slider.value() >= self.slider.maximum():
            self.slider.setValue(0)
        (self.timer.start if playing else self.timer.stop)()

    def _advance(self) -> None:
        records = self.recording.records
        now = records[self.slider.value()].time + self.speed * PLAY_MS / 1000
        index = self.recording.index_at(now)
        if index <= self.slider.value():
            index = self.slider.value() + 1
        if index >= len(records) - 1:
            index = len(records) - 1
            self.play_button.setChecked(False)
        self.slider.setValue(index)


def replay_main(log: Path, *, screenshot: Path | None = None, at: float | None = None) -> int:
    """Open the replay window on `log`; with `screenshot`, show the moment `at` (seconds;
    default the end), save the picture and quit. Exit 2 for a log that cannot be read."""
    import sys

    from PySide6.QtWidgets import QApplication

    from exmor.session.replay import ReplayError

    try:
        recording = Recording.load(log)
    except ReplayError as exc:
        print(f"exmor replay: {exc}", file=sys.stderr)
        return 2
    if screenshot is not None:
        headless_if_no_display()
    app = QApplication.instance() or QApplication(sys.argv[:1])
    window = ReplayWindow(recording)
    window.show()
    if screenshot is not None:
        index = len(recording.records) - 1 if at is None else recording.index_at(at)
        window.show_index(index)
        for _ in range(5):
            app.processEvents()
        ok = window.grab().save(str(screenshot))
        window.close()
        return 0 if ok else 1
    return app.exec()
