"""Looking back at a recorded run: `exmor replay LOG.csv`.

The window shows a run log (real robot or twin) as the main window shows a live run: the
map view with the arena, the goal, the pose, the paths, the grid map and an exploration's
sectors as they were at that moment, the stall banner while the robot was stuck, and the sensors panel with the readings in the run's
named values, the active level, the fired rule and its line of the rule file. A time
slider and Play/Pause move through the run. All it draws comes from
`exmor.session.replay` (no Qt there): the recorded ticks and settings, and the map rebuilt
from the recorded readings.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QFontDatabase
from PySide6.QtWidgets import (QDockWidget, QHBoxLayout, QLabel, QMainWindow, QPushButton,
                               QSlider, QStyle, QVBoxLayout, QWidget)

from exmor.body import SENSOR_NAMES
from exmor.session.replay import MapReplay, Recording
from exmor.session.session import State
from exmor.gui.arguments import save_picture
from exmor.gui.headless import display_problem, headless_if_no_display
from exmor.gui.map_view import MapView
from exmor.gui.runner import Rates, Snapshot
from exmor.gui.sensors_panel import SensorsPanel
from exmor.gui.stall_banner import StallBanner

PLAY_MS = 50
"""Play advances the slider every 50 ms, by the ticks of `speed` x 50 ms of run time."""

REPLAY_HINT = "right-drag: pan · wheel: zoom · F: fit · ←/→: a tick · space: play"


class ReplayMapView(MapView):
    """The map view without goal picking: a replay shows the recorded goal, it sets none."""

    hint = REPLAY_HINT

    def mousePressEvent(self, event) -> None:  # noqa: N802 - Qt's name
        if event.button() != Qt.MouseButton.LeftButton:
            super().mousePressEvent(event)


class ReplayWindow(QMainWindow):
    """One recording; `show_index(i)` shows its tick i."""

    def __init__(self, recording: Recording, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.recording = recording
        self.maps = MapReplay(recording)
        self.setWindowTitle(f"ExmoR replay — {recording.path.name}")
        self.resize(1300, 860)
        self.map_view = ReplayMapView()
        self.sensors = SensorsPanel()
        options = recording.options
        self.sensors.set_names(options.names)
        near = options.names.get("ir", "near")
        self.map_view.near_mm = near if near is not None else 30.0
        self.rule_line = QLabel()
        self.rule_line.setWordWrap(True)
        self.rule_line.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.rule_line.setFont(QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont))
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
        self.stall_banner = StallBanner()  # the stall as it was on the tick shown
        column.addWidget(self.stall_banner)
        column.addWidget(self.map_view, 1)
        column.addLayout(controls)
        self.setCentralWidget(centre)
        below = self.sensors.layout()
        below.insertWidget(below.count() - 1, self.rule_line)  # under the rule, above the stretch
        dock = QDockWidget("Sensors", self)
        dock.setWidget(self.sensors)
        self.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock)
        self._fit_sensor_columns()
        self.status = self.statusBar()
        self.timer = QTimer(self)
        self.timer.setInterval(PLAY_MS)
        self.timer.timeout.connect(self._advance)
        world = recording.world
        start = None
        if world is not None:
            start = world.start_pose
        self.map_view.set_scene(world, start, options.robot.body())
        self.sensors.set_sensor_names(options.robot.body().sensor_names)
        self.status.showMessage(self.describe())
        self.status.setToolTip(self.describe())  # the whole line, when the window cuts it
        self.show_index(0)

    def keyPressEvent(self, event) -> None:  # noqa: N802 - Qt's name
        """Space plays and pauses, the arrows step a tick, Home and End jump to the ends
        (keys the map view and the slider leave reach here)."""
        key, value = event.key(), self.slider.value()
        steps = {Qt.Key.Key_Left: value - 1, Qt.Key.Key_Right: value + 1,
                 Qt.Key.Key_Home: 0, Qt.Key.Key_End: self.slider.maximum()}
        if key == Qt.Key.Key_Space:
            self.play_button.toggle()
        elif key in steps:
            self.slider.setValue(steps[key])
        else:
            super().keyPressEvent(event)

    def _fit_sensor_columns(self) -> None:
        """Make the sensors table wide enough for its longest texts in these named values
        ("nothing seen", "≥ far" ...), so that no cell is cut to "noth…" at the dock's edge."""
        table = self.sensors.table
        metrics = table.fontMetrics()
        margin = 2 * (table.style().pixelMetric(QStyle.PixelMetric.PM_FocusFrameHMargin) + 1) + 8
        names = list(self.recording.options.names.table("ir"))
        widest = ([f"{i} {name}" for i, name in enumerate(SENSOR_NAMES)], ["1023"], ["9999", "∞"],
                  ["nothing seen"] + [f"{sign} {name}" for name in names for sign in "<≥"],
                  ["1023"])
        header = table.horizontalHeader()
        widths = [max([header.sectionSizeHint(col)]
                      + [metrics.horizontalAdvance(text) + margin for text in texts])
                  for col, texts in enumerate(widest)]
        for col, width in enumerate(widths):
            if col != 3:
                header.resizeSection(col, width)
        self.named_width = widths[3]
        table.setMinimumWidth(sum(widths) + 2 * table.frameWidth())

    def describe(self) -> str:
        """The run in one line: ticks, level, where it ran, how it ended, and what the
        replay cannot show and why."""
        recording = self.recording
        settings = recording.settings
        result = recording.result or {}
        robot = recording.options.robot.profile.title  # an older log: a Khepera I
        if recording.world is not None:
            where = f"the {robot} twin in {recording.world.name}"
        elif recording.world_problem:
            where = f"the {robot} twin (no arena: {recording.world_problem})"
        elif settings.get("port"):
            where = f"a {robot} at {settings['port']}"
        else:
            where = f"a {robot}" if settings else "an unknown link (the log has no sidecar)"
        ended = f"; it ended: {result.get('message')}" if result.get("message") else ""
        missing = f"; {recording.options_problem}" if recording.options_problem else ""
        return (f"{len(recording.records)} ticks, level {settings.get('level', '?')}, "
                f"on {where}{ended}{missing}")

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
        level = self.recording.settings.get("level")
        goal = self.recording.goal_at(index) if level != "explore" else None  # it sets its own
        self.map_view.set_goal(goal, active=level == "goal",
                               tolerance=self.recording.options.goal.distance_tolerance)
        self.map_view.set_snapshot(snapshot)
        self.stall_banner.show_snapshot(snapshot)
        self.sensors.show_record(record)
        self._show_rule(record.level, record.fired, record.time)
        self.time_label.setText(f"t = {record.time:.1f} s of {self.recording.duration:.1f} s")

    def _show_rule(self, level: str | None, fired: str | None, time: float) -> None:
        """The fired rule's line of the program as it ran then (file, or applied text)."""
        text = self.recording.rule_text(level, fired, time)
        program = self.recording.program_at(level, time)
        if text is None or program is None:
            shown = ""
        else:  # the trailing comment on a line of its own: the column is narrow
            rule, _, comment = text.partition("//")
            shown = f"{Path(program[0]).name}, rule {fired}:\n" \
                    f"{rule.rstrip()}" + (f"\n//{comment}" if comment else "")
        if self.rule_line.text() != shown:
            self.rule_line.setText(shown)
            self.rule_line.setToolTip(shown)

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
    elif QApplication.instance() is None and (problem := display_problem(
            f"exmor replay {log} --screenshot replay.png")) is not None:
        print(f"exmor replay: {problem}", file=sys.stderr)
        return 1
    app = QApplication.instance() or QApplication(sys.argv[:1])
    try:
        window = ReplayWindow(recording)  # (its map settings are read here)
    except ReplayError as exc:
        print(f"exmor replay: {exc}", file=sys.stderr)
        return 2
    window.show()
    if screenshot is not None:
        index = len(recording.records) - 1 if at is None else recording.index_at(at)
        window.show_index(index)
        for _ in range(5):
            app.processEvents()
        ok = save_picture(window, screenshot)
        window.close()
        return 0 if ok else 1
    return app.exec()
