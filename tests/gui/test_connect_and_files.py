"""Connecting (twin worlds, a port or URL) and the File menu's examples."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
from PySide6.QtWidgets import QApplication

from exmor.gui.connect_dialog import ConnectDialog, LinkChoice, baud_choices
from tests.gui.conftest import RULES, WORLDS, run_until

pytestmark = pytest.mark.gui


def test_the_connect_dialog_offers_worlds_ports_and_bauds(qtbot):
    dialog = ConnectDialog(LinkChoice(True))
    qtbot.addWidget(dialog)
    worlds = [dialog.world.itemData(i) for i in range(dialog.world.count())]
    assert worlds[0] is None and WORLDS / "one_obstacle.toml" in worlds
    dialog.world.setCurrentIndex(worlds.index(WORLDS / "one_obstacle.toml"))
    dialog.seed.setValue(7)
    assert dialog.choice() == LinkChoice(True, WORLDS / "one_obstacle.toml", 7, False)
    assert [dialog.baud.itemData(i) for i in range(dialog.baud.count())] == list(baud_choices())
    assert dialog.port.findText("ksim://") >= 0  # after the ports list_ports() found
    dialog.port_button.setChecked(True)
    dialog.port.setEditText("/dev/ttyUSB0")
    dialog.baud.setCurrentIndex(dialog.baud.findData(38400))
    assert dialog.choice() == LinkChoice(False, port="/dev/ttyUSB0", baud=38400)


def test_connecting_to_a_world_and_to_a_url(qtbot, window, host):
    assert window.connect_to(LinkChoice(True, WORLDS / "labyrinth.toml", 3, True))
    assert host.session.link.world.name == window.map_view.world.name
    assert "seed 3" in window.status.link.text()
    assert window.controls.speed.isEnabled()
    assert window.connect_to(LinkChoice(False, port="ksim://?seed=2", baud=9600))
    assert host.session.link.description == "twin: ksim://?seed=2"
    window.frame()
    assert not window.controls.speed.isEnabled()  # the URL's twin keeps its own clock
    run_until(qtbot, host, 5)


def test_a_port_that_cannot_open_is_reported(qtbot, window, host):
    assert not window.connect_to(LinkChoice(False, port="/dev/no-such-port", baud=9600))
    assert host.session is None
    assert "no-such-port" in window.status.error.toolTip()
    window.frame()
    assert not window.controls.start.isEnabled()
    assert window.connect_to(LinkChoice(True))  # back on the twin


def test_the_example_worlds_and_rules_are_in_the_file_menu(qtbot, window, host):
    menu = window.file_menu
    worlds = {a.text(): a for a in menu.worlds.actions()}
    assert "labyrinth.toml" in worlds
    worlds["l_room.toml"].trigger()
    assert host.session.link.world.name == "L-shaped room"
    rules = {a.text(): a for a in menu.rules.actions()}
    rules["wall_follow_left.rules"].trigger()
    assert window.editor.path == RULES / "wall_follow_left.rules"


def test_the_wheel_zooms_about_the_cursor(qtbot, window):
    view = window.map_view
    view.fit()
    scale = view._scale
    where = QPointF(view.width() * 0.3, view.height() * 0.4)
    under = view.start_point(where)
    event = QWheelEvent(where, view.mapToGlobal(where), QPoint(0, 0), QPoint(0, 240),
                        Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier,
                        Qt.ScrollPhase.NoScrollPhase, False)
    QApplication.sendEvent(view, event)
    assert view._scale == pytest.approx(scale * 1.15 ** 2)
    after = view.start_point(where)
    assert after.x() == pytest.approx(under.x(), abs=0.5)
    assert after.y() == pytest.approx(under.y(), abs=0.5)
