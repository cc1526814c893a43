"""Run controls: start, pause, single step, stop, reset, and the twin's speed.

The actions only forward to the host; which of them make sense is read from the
session's state each frame, so a button is never enabled for something the core would
refuse. Stop is always enabled while a run exists: it must work at any moment.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QComboBox, QToolBar, QWidget

from exmor.session.session import State
from exmor.gui.host import SessionHost

SPEEDS: tuple[tuple[str, float | None], ...] = (
    ("real time", 1.0), ("2×", 2.0), ("10×", 10.0), ("as fast as possible", None))

SPEED_TIP = ("the twin's speed (changes while it runs); as fast as possible, the window "
             "draws only 2 or 3 frames a second, so that the loop keeps its full speed")
"""The twin's speeds, as PacedClock rates."""


class RunControls(QObject):
    """The run's actions and the speed box, kept in step with the session's state."""

    def __init__(self, host: SessionHost, parent: QWidget) -> None:
        super().__init__(parent)
        self.host = host
        self.start = self._action(parent, "Start", "F5", "start the run (or resume it)",
                                  host.start)
        self.pause = self._action(parent, "Pause", "F6", "stop the motors and hold",
                                  host.pause)
        self.step = self._action(parent, "Step", "F10",
                                 "run one tick, then stop the motors again", host.step)
        self.stop = self._action(parent, "Stop", "Esc",
                                 "end the run and stop the motors now", host.stop)
        self.stop.setShortcuts([QKeySequence("Esc"), QKeySequence("Ctrl+.")])
        self.reset = self._action(parent, "Reset", "Ctrl+R",
                                  "a new session: the robot back at the start", host.reset)
        self.speed = QComboBox()
        self.speed.setToolTip(SPEED_TIP)
        for label, rate in SPEEDS:
            self.speed.addItem(label, rate)
        self.speed.currentIndexChanged.connect(
            lambda i: host.set_rate(self.speed.itemData(i)))
        self.select_rate(host.choices.rate)
        host.rate_changed.connect(self.select_rate)  # also when set by a preset or a test
        self.update_state(host.state())

    @staticmethod
    def _action(parent: QWidget, text: str, key: str, tip: str,
                slot: Callable[[], None]) -> QAction:
        action = QAction(text, parent)
        action.setShortcut(QKeySequence(key))
        action.setToolTip(f"{tip} ({key})")
        action.triggered.connect(lambda _=False: slot())
        return action

    def add_to(self, toolbar: QToolBar) -> None:
        for action in (self.start, self.pause, self.step, self.stop, self.reset):
            toolbar.addAction(action)
        start = toolbar.widgetForAction(self.start)
        if start is not None:  # wide enough for "Resume" too
            start.setMinimumWidth(start.fontMetrics().horizontalAdvance("Resume") + 18)
        button = toolbar.widgetForAction(self.stop)
        if button is not None:  # the stop button must be found at a glance
            button.setStyleSheet("QToolButton { color: white; background: #c62828; "
                                 "font-weight: bold; padding: 3px 10px; border-radius: 3px; }"
                                 "QToolButton:disabled { background: #d8a0a0; }")
        toolbar.addSeparator()
        toolbar.addWidget(self.speed)

    def select_rate(self, rate: float | None) -> None:
        """Show (and use) one of the speeds."""
        for i in range(self.speed.count()):
            if self.speed.itemData(i) == rate:
                if i != self.speed.currentIndex():
                    self.speed.setCurrentIndex(i)
                return

    def update_state(self, state: State | None) -> None:
        exists = state is not None
        running = state is State.RUNNING
        self.start.setEnabled(exists and state in (State.IDLE, State.PAUSED, State.FINISHED))
        self.start.setText("Resume" if state is State.PAUSED else "Start")
        self.pause.setEnabled(running)
        self.step.setEnabled(exists and state in (State.IDLE, State.PAUSED, State.FINISHED))
        self.stop.setEnabled(exists)
        self.reset.setEnabled(True)
        self.speed.setEnabled(self.host.paced)
        self.speed.setToolTip(SPEED_TIP if self.host.paced
                              else "only the twin's speed can be changed")
