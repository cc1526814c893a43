"""The main window: the map in the middle, panels in docks, one timer drawing frames.

The window holds no control logic: the host (injected) owns the session, the panels
forward the user's choices to it, and a 30 Hz timer pulls the runner's latest snapshot
and hands it to the map, the sensors panel, the editor and the status bar. At most 30
frames a second are drawn, and only when something changed; when the twin runs as fast as
it can, a `FramePacer` spaces the frames so that drawing (which holds the GIL the loop
needs) takes a small, fixed share of the time.
"""

from __future__ import annotations

import time
from pathlib import Path

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QAction, QCloseEvent, QKeySequence
from PySide6.QtWidgets import (QDockWidget, QFileDialog, QGroupBox, QMainWindow, QMessageBox,
                               QToolBar, QVBoxLayout, QWidget)

from exmor.session.explain import explain_tick
from exmor.session.session import State
from exmor.gui import switch_interval
from exmor.gui.gc_guard import MainThreadCollector
from exmor.gui.connect_dialog import ConnectDialog, LinkChoice
from exmor.gui.controls import RunControls
from exmor.gui.file_menu import build_file_menu
from exmor.gui.frame_pacer import FRAME_S, FramePacer
from exmor.gui.runner import MAP_IMAGE_EVERY_S
from exmor.gui.goal_panel import GoalPanel
from exmor.gui.host import SessionHost
from exmor.gui.levels_panel import LevelsPanel
from exmor.gui.link_banner import LinkBanner
from exmor.gui.map_view import MapView
from exmor.gui.options_dialog import OptionsDialog
from exmor.gui.previous_run import PreviousRunActions
from exmor.gui.resources import examples_dir
from exmor.gui.rule_editor import RuleEditor
from exmor.gui.sensors_panel import SensorsPanel
from exmor.gui.outcome_banner import OutcomeBanner
from exmor.gui.stall_banner import StallBanner
from exmor.gui.status import StatusBar

_NEVER = object()
"""The last frame's key before any frame: the next frame always draws."""


class MainWindow(QMainWindow):
    def __init__(self, host: SessionHost, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._collector = MainThreadCollector(self)  # no GC on the loop's thread
        switch_interval.acquire()  # the GUI thread breaks into the loop less often
        self._switch_released = False
        self.host = host
        self.setWindowTitle("ExmoR")
        self.resize(1500, 920)
        self.map_view = MapView()
        self.link_banner = LinkBanner()
        self.stall_banner = StallBanner()
        self.outcome_banner = OutcomeBanner()
        centre = QWidget()
        column = QVBoxLayout(centre)
        column.setContentsMargins(0, 0, 0, 0)
        column.setSpacing(0)
        column.addWidget(self.link_banner)
        column.addWidget(self.outcome_banner)
        column.addWidget(self.stall_banner)
        column.addWidget(self.map_view, 1)
        self.setCentralWidget(centre)
        self.status = StatusBar()
        self.setStatusBar(self.status)
        self.controls = RunControls(host, self)
        self.levels = LevelsPanel(host)
        self.goal_panel = GoalPanel(host)
        self.sensors = SensorsPanel()
        self.sensors.set_explainer(self._explain)
        self.editor = RuleEditor(host)
        self._build_docks()
        self._build_actions()
        self._last_frame: object = _NEVER
        self._reported_result = None
        self._ask_before_close = True
        self._closed = False

        host.session_changed.connect(self._session_changed)
        host.goal_changed.connect(self._goal_changed)
        host.commanded.connect(self.frame)
        host.options_changed.connect(self._options_changed)
        host.message.connect(lambda text: self.status.showMessage(text, 6000))
        host.error.connect(self.status.set_error)
        host.session_failed.connect(self._session_failed)
        self.link_banner.reconnect_asked.connect(self.reconnect)
        self.link_banner.connect_asked.connect(self.ask_connect)
        self.map_view.goal_picked.connect(host.set_goal)
        self.pacer = FramePacer()
        self.timer = QTimer(self)
        self.timer.setInterval(round(FRAME_S * 1000))
        self.timer.timeout.connect(self.frame)
        self.timer.start()
        if host.startup_problem():
            self.status.set_error(host.startup_problem())
        self._session_changed()

    # -- building -------------------------------------------------------------------

    def _dock(self, title: str, widget: QWidget, name: str) -> QDockWidget:
        dock = QDockWidget(title, self)
        dock.setObjectName(name)
        dock.setWidget(widget)
        dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable
                         | QDockWidget.DockWidgetFeature.DockWidgetFloatable
                         | QDockWidget.DockWidgetFeature.DockWidgetClosable)
        return dock

    def _build_docks(self) -> None:
        experiment = QWidget()
        column = QVBoxLayout(experiment)
        column.setContentsMargins(2, 2, 2, 2)
        for title, panel in (("Levels and controllers", self.levels),
                             ("Goal (start frame)", self.goal_panel)):
            box = QGroupBox(title)
            QVBoxLayout(box).addWidget(panel)
            column.addWidget(box)
        column.addStretch(1)
        self.experiment_dock = self._dock("Experiment", experiment, "experiment")
        self.sensors_dock = self._dock("Sensors", self.sensors, "sensors")
        self.rules_dock = self._dock("Rules", self.editor, "rules")
        right = Qt.DockWidgetArea.RightDockWidgetArea
        self.addDockWidget(right, self.experiment_dock)
        self.addDockWidget(right, self.rules_dock)
        self.splitDockWidget(self.experiment_dock, self.rules_dock, Qt.Orientation.Horizontal)
        self.splitDockWidget(self.experiment_dock, self.sensors_dock, Qt.Orientation.Vertical)
        self._laid_out = False

    def _build_actions(self) -> None:
        self.connect_action = QAction("Connect…", self)
        self.connect_action.setShortcut(QKeySequence("Ctrl+K"))
        self.connect_action.setToolTip("the twin in a world, or a robot on a serial port")
        self.connect_action.triggered.connect(self.ask_connect)
        self.options_action = QAction("Options…", self)
        self.options_action.setShortcut(QKeySequence("Ctrl+,"))
        self.options_action.setToolTip("named values, motor, goal, robot, link, loop, "
                                       "calibration")
        self.options_action.triggered.connect(self.ask_options)
        self.fit_action = QAction("Fit", self)
        self.fit_action.setShortcut(QKeySequence("Ctrl+0"))
        self.fit_action.setToolTip("show the whole arena (F on the map, Ctrl+0)")
        self.fit_action.triggered.connect(self.map_view.fit)
        self.quit_action = QAction("Quit", self)
        self.quit_action.setShortcut(QKeySequence.StandardKey.Quit)
        self.quit_action.setShortcutContext(Qt.ShortcutContext.ApplicationShortcut)
        self.quit_action.triggered.connect(self.close)

        toolbar = QToolBar("Run")
        toolbar.setObjectName("run-toolbar")
        toolbar.addAction(self.connect_action)
        toolbar.addSeparator()
        self.controls.add_to(toolbar)
        toolbar.addSeparator()
        toolbar.addAction(self.fit_action)
        toolbar.addAction(self.options_action)
        self.addToolBar(toolbar)

        self.file_menu = build_file_menu(self)
        run = self.menuBar().addMenu("&Run")
        for action in (self.controls.start, self.controls.pause, self.controls.step,
                       self.controls.stop, self.controls.reset):
            run.addAction(action)
        settings = self.menuBar().addMenu("&Options")
        settings.addAction(self.options_action)
        view = self.menuBar().addMenu("&View")
        view.addAction(self.fit_action)
        for dock in (self.experiment_dock, self.sensors_dock, self.rules_dock):
            view.addAction(dock.toggleViewAction())
        self.previous_run = PreviousRunActions(self.host, self.map_view, view)

    # -- host events ----------------------------------------------------------------

    def _session_changed(self) -> None:
        session = self.host.session
        self._last_frame = _NEVER
        self._reported_result = None
        if session is not None:
            self.link_banner.hide()
        if session is None:
            self.map_view.set_disconnected()
            self.status.set_link(None, False)
            self.setWindowTitle("ExmoR — not connected")
        else:
            body = self.host.options.robot.body()
            self.sensors.set_sensor_names(body.sensor_names)
            self.map_view.set_scene(session.link.world, session.start_world_pose, body)
            self.status.set_link(session.link.description, session.link.twin is not None)
            self.status.set_error(None)
            self.setWindowTitle(f"ExmoR — {session.link.description}")
        self._goal_changed()
        self._options_changed()
        self.frame()

    def _goal_changed(self) -> None:
        session = self.host.session
        active = session is not None and session.goal_level is not None
        tolerance = self.host.options.goal.distance_tolerance
        exploring = self.host.experiment.level == "explore"  # it sets its own goals
        self.map_view.set_goal(None if exploring else self.host.goal, active=active,
                               tolerance=tolerance)
        self.goal_panel.show_goal(self.host.goal)

    def _options_changed(self) -> None:
        names = self.host.options.names
        self.sensors.set_names(names)
        near = names.get("ir", "near")
        self.map_view.near_mm = near if near is not None else 30.0
        self._goal_changed()
        self._last_frame = _NEVER

    # -- frames ---------------------------------------------------------------------

    def frame(self) -> None:
        """Pull the latest state and draw it, if it changed since the last frame."""
        started = time.thread_time()
        painted = self.map_view.take_paint_cost()
        host = self.host
        state = host.state()
        self.controls.update_state(state)
        self.levels.update_state(state)
        snap = host.snapshot()
        key = None if snap is None else (snap.version, snap.state, snap.ticks)
        if key != self._last_frame:
            self._draw(snap, force_text=snap is None or snap.state is not State.RUNNING)
            self._last_frame = key
        self.pacer.record(painted + time.thread_time() - started)
        free = host.free_running
        self.timer.setInterval(round(self.pacer.interval(free) * 1000))
        if host.runner is not None:
            host.runner.map_every_s = self.pacer.map_interval(free, MAP_IMAGE_EVERY_S)

    def _draw(self, snap, *, force_text: bool) -> None:
        session = self.host.session
        if session is not None:
            self.map_view.set_start(session.start_world_pose)
        self.map_view.set_snapshot(snap)
        self.outcome_banner.show_snapshot(snap)  # cheap: it changes only as runs end, start
        if self.pacer.text_due(time.monotonic(), force=force_text):
            self.stall_banner.show_snapshot(snap)
            self.status.show_snapshot(snap)
            record = snap.record if snap is not None else None
            self.sensors.show_record(record)
            self.editor.show_fired(record.level if record else None,
                                   record.fired if record else None)
        self.file_menu.update_map_action()
        if snap is not None and snap.result is not None \
                and snap.result is not self._reported_result:
            self._reported_result = snap.result  # its words: the outcome banner's
            if snap.result.link_failed:
                self._link_lost(snap.result)

    def _explain(self, record):
        """Why the shown tick's rule fired, from the session's levels (display rate)."""
        session = self.host.session
        return explain_tick(session.levels, record) if session is not None else None

    # -- a failed link ----------------------------------------------------------------

    def _link_lost(self, result) -> None:
        session = self.host.session
        where = session.link.description if session is not None else "the robot"
        detail = result.message.removeprefix("link failure: ")
        self.link_banner.show_failure(
            f"The link to {where} failed after {result.ticks} ticks; the run has ended and "
            "the motors were stopped where the link still allowed it.",
            f"{detail} — check the cable and the robot's power, then Reconnect.")

    def _session_failed(self, message: str) -> None:
        self.link_banner.show_failure("Could not start a session.", message)

    def reconnect(self) -> bool:
        """Open the same link again (a new session, the robot ready to start)."""
        self.link_banner.hide()
        return self.host.reset()

    # -- dialogs --------------------------------------------------------------------

    def link_choice(self) -> LinkChoice:
        exp = self.host.experiment
        link, robot = exp.options.link, exp.options.robot.model
        if exp.port is not None:
            return LinkChoice(False, port=exp.port, baud=link.baud, robot=robot)
        return LinkChoice(True, exp.world, exp.seed, exp.ideal, baud=link.baud, robot=robot)

    def ask_connect(self) -> None:
        dialog = ConnectDialog(self.link_choice(), self)
        try:
            if dialog.exec() != ConnectDialog.DialogCode.Accepted:
                return
            choice = dialog.choice()
        finally:
            dialog.deleteLater()  # a dialog per click must not pile up under the window
        self.connect_to(choice)

    def connect_to(self, choice: LinkChoice) -> bool:
        if choice.twin:
            return self.host.connect_twin(choice.world, seed=choice.seed, ideal=choice.ideal,
                                          robot=choice.robot)
        if not choice.port:
            QMessageBox.warning(self, "Connect", "Name a serial port (or a ksim:// URL).")
            return False
        return self.host.connect_port(choice.port, choice.baud, robot=choice.robot)

    def ask_options(self) -> None:
        dialog = OptionsDialog(self.host, self)
        try:
            dialog.exec()
        finally:
            dialog.deleteLater()  # a dialog per click must not pile up under the window

    def ask_world(self) -> None:
        name, _ = QFileDialog.getOpenFileName(self, "Open a world",
                                              str(examples_dir() / "worlds"),
                                              "Worlds (*.toml);;All files (*)")
        if name:
            self.host.connect_twin(Path(name))

    def showEvent(self, event) -> None:  # noqa: N802 - Qt's name
        """Give the map most of the window the first time it is shown (dock sizes only
        take effect once the window has its size)."""
        super().showEvent(event)
        if not self._laid_out:
            self._laid_out = True
            width = self.width()
            self.resizeDocks([self.experiment_dock, self.rules_dock],
                             [int(width * 0.24), int(width * 0.28)], Qt.Orientation.Horizontal)
            self.resizeDocks([self.experiment_dock, self.sensors_dock], [420, 330],
                             Qt.Orientation.Vertical)

    # -- closing --------------------------------------------------------------------

    def closeEvent(self, event: QCloseEvent) -> None:  # noqa: N802 - Qt's name
        """Every way the window ends stops the run and the motors and closes the link;
        rules in no file are saved, discarded or the close cancelled first (the user's
        word), or kept beside the options for the next window (`close_keeping_edits`)."""
        if not self._closed:
            if self._ask_before_close and not self.editor.may_close():
                event.ignore()
                return
            self.editor.stop_keeping(keep=not self._ask_before_close)
            self._closed = True
        self.timer.stop()
        self.host.close()
        self._collector.release()
        if not self._switch_released:
            self._switch_released = True
            switch_interval.release()
        event.accept()
        super().closeEvent(event)

    def close_keeping_edits(self) -> None:
        """Close without asking (Ctrl-C in the terminal, where no one sees a question):
        rules in no file stay beside the options and the next window offers them back."""
        self._ask_before_close = False
        self.close()

    @property
    def running(self) -> bool:
        return self.host.state() is State.RUNNING
