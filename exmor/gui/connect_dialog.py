"""The connect dialog: which robot, then its twin in a world or the robot itself on a
serial port at a baud rate (one the robot speaks)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (QButtonGroup, QCheckBox, QComboBox, QDialog, QDialogButtonBox,
                               QFileDialog, QFormLayout, QGroupBox, QHBoxLayout, QPushButton,
                               QRadioButton, QSpinBox, QVBoxLayout, QWidget)

from exmor.khepera.ports import list_ports
from exmor.khepera.profiles import DEFAULT_ROBOT, PROFILES
from exmor.session.options import LinkOptions
from exmor.gui.resources import example_files, examples_dir

BUILT_IN = ("the built-in world (the goal level: an open arena, 1400 × 1400 mm; "
            "the others: an empty box, 600 × 450 mm)")


def baud_choices() -> tuple[int, ...]:
    """The baud rates the options allow (from the options' own metadata)."""
    setting = next(s for s in LinkOptions.SETTINGS if s.key == "baud")
    return tuple(setting.choices)


@dataclass(frozen=True)
class LinkChoice:
    """What the user picked: the robot (a profile's name), and a world for its twin (None:
    the built-in box) or a port."""

    twin: bool
    world: Path | None = None
    seed: int = 0
    ideal: bool = False
    port: str = ""
    baud: int = 9600
    robot: str = DEFAULT_ROBOT


class ConnectDialog(QDialog):
    def __init__(self, current: LinkChoice, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Connect")
        self.robot = QComboBox()
        for profile in PROFILES.values():
            self.robot.addItem(profile.title, profile.name)
        self.robot.setToolTip("the robot driven: its protocol, units and body; its twin "
                              "behaves as it does (docs/robots.md)")
        robot_row = QFormLayout()
        robot_row.addRow("robot", self.robot)
        self.twin_button = QRadioButton("Its twin (simulated)")
        self.port_button = QRadioButton("The robot itself, on a serial port")
        group = QButtonGroup(self)
        group.addButton(self.twin_button)
        group.addButton(self.port_button)

        self.world = QComboBox()
        self.world.addItem(BUILT_IN, None)
        for path in example_files("worlds", "*.toml"):
            self.world.addItem(path.stem.replace("_", " "), path)
        browse = QPushButton("File…")
        browse.clicked.connect(self._browse_world)
        self.seed = QSpinBox()
        self.seed.setRange(0, 2**31 - 1)
        self.seed.setToolTip("seed of the twin's noise: the same seed gives the same run")
        self.ideal = QCheckBox("no noise (ideal wheels and sensors)")
        twin_box = QGroupBox()
        twin_form = QFormLayout(twin_box)
        row = QHBoxLayout()
        row.addWidget(self.world, 1)
        row.addWidget(browse)
        twin_form.addRow("world", row)
        twin_form.addRow("seed", self.seed)
        twin_form.addRow("", self.ideal)

        self.port = QComboBox()
        self.port.setEditable(True)
        self.port.setToolTip("a device such as /dev/ttyUSB0 or COM3, or a ksim:// URL")
        refresh = QPushButton("Refresh")
        refresh.clicked.connect(self.refresh_ports)
        self.baud = QComboBox()
        port_box = QGroupBox()
        port_form = QFormLayout(port_box)
        row = QHBoxLayout()
        row.addWidget(self.port, 1)
        row.addWidget(refresh)
        port_form.addRow("port", row)
        port_form.addRow("baud", self.baud)

        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                   | QDialogButtonBox.StandardButton.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addLayout(robot_row)
        layout.addWidget(self.twin_button)
        layout.addWidget(twin_box)
        layout.addWidget(self.port_button)
        layout.addWidget(port_box)
        layout.addWidget(buttons)
        self.twin_button.toggled.connect(twin_box.setEnabled)
        self.port_button.toggled.connect(port_box.setEnabled)
        self.refresh_ports()
        self._show(current)
        self.robot.currentIndexChanged.connect(lambda _: self._offer_bauds())

    def _show(self, current: LinkChoice) -> None:
        (self.twin_button if current.twin else self.port_button).setChecked(True)
        self.world.parentWidget().setEnabled(current.twin)
        self.port.parentWidget().setEnabled(not current.twin)
        if current.world is not None:
            self._select_world(current.world)
        self.seed.setValue(current.seed)
        self.ideal.setChecked(current.ideal)
        if current.port:
            self.port.setEditText(current.port)
        self.robot.setCurrentIndex(max(self.robot.findData(current.robot), 0))
        self._offer_bauds(current.baud)

    def _offer_bauds(self, wanted: int | None = None) -> None:
        """The rates the chosen robot speaks (and the options allow): the one shown stays
        when the robot speaks it, else the robot's usual one is chosen."""
        profile = PROFILES[self.robot.currentData()]
        wanted = wanted if wanted is not None else self.baud.currentData()
        self.baud.clear()
        for baud in baud_choices():
            if baud in profile.baud_rates:
                self.baud.addItem(str(baud), baud)
        index = self.baud.findData(wanted)
        self.baud.setCurrentIndex(index if index >= 0 else
                                  self.baud.findData(profile.default_baud))

    def refresh_ports(self) -> None:
        """The serial ports pyserial finds now, then the twin's URL."""
        text = self.port.currentText()
        self.port.clear()
        for info in list_ports():
            self.port.addItem(f"{info.device}", info.device)
            self.port.setItemData(self.port.count() - 1, info.description or info.hardware_id,
                                  Qt.ItemDataRole.ToolTipRole)
        self.port.addItem("ksim://", "ksim://")
        if text:
            self.port.setEditText(text)

    def _select_world(self, path: Path) -> None:
        for i in range(self.world.count()):
            if self.world.itemData(i) == path:
                self.world.setCurrentIndex(i)
                return
        self.world.addItem(path.name, path)
        self.world.setCurrentIndex(self.world.count() - 1)

    def _browse_world(self) -> None:
        name, _ = QFileDialog.getOpenFileName(self, "Open a world", str(examples_dir() / "worlds"),
                                              "Worlds (*.toml);;All files (*)")
        if name:
            self._select_world(Path(name))

    def choice(self) -> LinkChoice:
        robot = self.robot.currentData()
        if self.twin_button.isChecked():
            return LinkChoice(True, self.world.currentData(), self.seed.value(),
                              self.ideal.isChecked(), robot=robot)
        return LinkChoice(False, port=self.port.currentText().strip(),
                          baud=int(self.baud.currentData()), robot=robot)
