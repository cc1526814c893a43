"""The goal typed in: X, Y and an optional heading, in the start frame.

The same goal can be clicked on the map; both go through the host, which hands it to a
running goal level at once, or, on the twin, refuses a goal outside the arena or on an
obstacle (the panel then shows why). The fields say their frame and sign, because the
goal speaks the mathematician's way (y to the left, headings counter-clockwise), unlike
the rules.
"""

from __future__ import annotations

from PySide6.QtWidgets import QFormLayout, QLabel, QLineEdit, QPushButton, QWidget

from exmor.behaviours.percept import Goal
from exmor.gui.host import SessionHost
from exmor.session.experiment import goal_at_start


class GoalPanel(QWidget):
    def __init__(self, host: SessionHost, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.host = host
        self.x = QLineEdit()
        self.x.setToolTip("mm ahead of the start pose")
        self.y = QLineEdit()
        self.y.setToolTip("mm to the left of the start pose (negative: to the right)")
        self.heading = QLineEdit()
        self.heading.setPlaceholderText("any")
        self.heading.setToolTip("degrees counter-clockwise from the start heading at the "
                                "goal; empty: any heading")
        self.set_button = QPushButton("Set goal")
        self.set_button.clicked.connect(self.submit)
        for field in (self.x, self.y, self.heading):
            field.returnPressed.connect(self.submit)
        self.problem = QLabel()
        self.problem.setStyleSheet("color: #b00000;")
        self.problem.setWordWrap(True)
        form = QFormLayout(self)
        form.setContentsMargins(4, 4, 4, 4)
        form.addRow("X (mm ahead)", self.x)
        form.addRow("Y (mm left)", self.y)
        form.addRow("heading (° ccw)", self.heading)
        form.addRow("", self.set_button)
        form.addRow(self.problem)
        self.show_goal(host.goal)

    def show_goal(self, goal: Goal | None) -> None:
        """Show a goal (set by a click on the map, or at start)."""
        if goal is None:
            for field in (self.x, self.y, self.heading):
                field.clear()
            return
        self.x.setText(f"{goal.x:g}")
        self.y.setText(f"{goal.y:g}")
        self.heading.setText("" if goal.heading_deg is None else f"{goal.heading_deg:g}")
        self.problem.clear()

    def submit(self) -> Goal | None:
        """Read the fields as the core reads a typed goal ("X,Y[,HEADING]")."""
        parts = [self.x.text().strip(), self.y.text().strip()]
        heading = self.heading.text().strip()
        if heading:
            parts.append(heading)
        for name, part in zip(("X", "Y", "heading"), parts):
            if "," in part:  # joined, "400,5" and "-300" would be the goal 400, 5, -300
                self.problem.setText(f"{name}: {part!r} is not one number (a field holds one; "
                                     f"numbers take a decimal point: {part.replace(',', '.')})")
                return None
        try:
            goal = Goal.parse(",".join(parts))
        except ValueError as exc:
            self.problem.setText(str(exc))
            return None
        refused = self.host.set_goal(goal)
        if refused is not None:  # the twin knows the robot cannot stand there
            self.problem.setText(refused)
            return None
        # set, but reached before the robot moves (typed in metres, most likely): say so
        self.problem.setText(goal_at_start(goal, self.host.options.goal.distance_tolerance)
                             or "")
        return goal
