"""Connecting (twin worlds, a port or URL) and the File menu's examples."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
from PySide6.QtWidgets import QApplication

from exmor.gui.connect_dialog import ConnectDialog, LinkChoice, baud_choices
from tests.gui.conftest import RULES, WAIT_MS, WORLDS, run_until

pytestmark = pytest.mark.gui


def test_the_connect_dialog_offers_worlds_ports_and_the_robots_bauds(qtbot):
    dialog = ConnectDialog(LinkChoice(True))
    qtbot.addWidget(dialog)
    worlds = [dialog.world.itemData(i) for i in range(dialog.world.count())]
    assert worlds[0] is None and WORLDS / "one_obstacle.toml" in worlds
    dialog.world.setCurrentIndex(worlds.index(WORLDS / "one_obstacle.toml"))
    dialog.seed.setValue(7)
    assert dialog.choice() == LinkChoice(True, WORLDS / "one_obstacle.toml", 7, False)
    # a Khepera I is jumpered to one of three rates (the options allow two more, for others)
    assert [dialog.baud.itemData(i) for i in range(dialog.baud.count())] == [9600, 19200, 38400]
    assert set(baud_choices()) > {9600, 19200, 38400}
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
    assert host.session.link.description == "Khepera I twin: ksim://?seed=2"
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
    rules["wall_follow_left.rules"].trigger()  # "level: forward" in its header
    assert window.editor.path == RULES / "wall_follow_left.rules"
    assert window.editor.level == "forward"
    assert host.rules_path("forward") == RULES / "wall_follow_left.rules"
    assert host.controller("forward") is not None
    fuzzy = {a.text(): a for a in menu.fuzzy.actions()}
    assert set(fuzzy) >= {"avoid.fcl", "goal_approach.fcl", "wall_follow_left.fcl"}
    fuzzy["avoid.fcl"].trigger()
    assert type(host.controller("avoid")).__name__ == "FuzzyController"
    assert window.editor.level == "avoid" and window.editor.path.name == "avoid.fcl"
    assert "avoid.fcl is now the avoid level's controller" in window.status.currentMessage()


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


def test_save_run_log_copies_every_tick_so_far_while_the_robot_runs(qtbot, window, host,
                                                                     runs_dir, tmp_path,
                                                                     monkeypatch):
    from PySide6.QtWidgets import QFileDialog

    run_until(qtbot, host, 40)
    live = host.session.runlog.path
    assert live.parent == runs_dir  # every session streams its log to the runs folder
    window.frame()
    assert window.file_menu.save_log.isEnabled()
    target = tmp_path / "mine.csv"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(target), ""))
    window.file_menu.save_log.trigger()  # while running: taken between two ticks
    rows = target.read_text().splitlines()
    assert rows[0].startswith("tick,time,raw0") and len(rows) >= 41
    ticks = [int(row.split(",")[0]) for row in rows[1:]]
    assert ticks == list(range(ticks[0], ticks[0] + len(ticks)))  # no row lost or torn
    assert target.with_suffix(".json").exists()
    assert "saved" in window.status.currentMessage()
    host.stop()
    qtbot.waitUntil(lambda: host.session.result is not None, timeout=WAIT_MS)
    host.reset()  # a new session: a new log, the old one kept
    assert host.session.runlog.path != live and live.exists()


def test_an_unusable_runs_folder_is_said_and_the_run_goes_on_unlogged(qtbot, tmp_path,
                                                                      options_path):
    from exmor.gui.host import SessionHost
    from exmor.gui.main_window import MainWindow

    blocker = tmp_path / "runs"
    blocker.write_text("a file where the folder should be")
    host = SessionHost(options_path, runs_dir=blocker)
    errors = []
    host.error.connect(errors.append)
    window = MainWindow(host)
    qtbot.addWidget(window)
    host.set_rate(None)
    assert host.connect_twin(None)
    assert any("cannot keep run logs there" in e and str(blocker) in e for e in errors)
    assert host.session.runlog is None
    window.frame()
    assert not window.file_menu.save_log.isEnabled()
    run_until(qtbot, host, 5)
    host.stop()
    window.close()


def test_a_lost_link_says_so_in_plain_words_and_reconnects(qtbot, window, host):
    assert window.connect_to(LinkChoice(False, port="ksim://?disconnect=120", baud=9600))
    host.start()
    qtbot.waitUntil(lambda: host.session.result is not None, timeout=WAIT_MS)
    result = host.session.result
    assert result.link_failed and result.outcome.value == "error"
    window.frame()
    banner = window.link_banner
    assert banner.isVisible()
    text = banner.text.text()
    assert "link to Khepera I twin: ksim://?disconnect=120 failed" in text and "motors" in text
    assert "Traceback" not in text
    assert not window.outcome_banner.isVisible()  # the link's bar says it, with Reconnect
    first = host.session
    qtbot.mouseClick(banner.reconnect, Qt.MouseButton.LeftButton)
    assert host.session is not first and host.session.result is None
    assert not banner.isVisible()
    run_until(qtbot, host, 5)  # the new link works
    host.stop()


def test_a_port_that_is_not_there_offers_to_try_again(qtbot, window, host, tmp_path):
    missing = str(tmp_path / "ttyUSB9")
    assert not window.connect_to(LinkChoice(False, port=missing, baud=9600))
    banner = window.link_banner
    assert banner.isVisible()
    assert "Could not start a session" in banner.text.text() and "ttyUSB9" in banner.text.text()
    assert host.session is None
    qtbot.mouseClick(banner.dismiss, Qt.MouseButton.LeftButton)
    assert not banner.isVisible()
    assert window.connect_to(LinkChoice(True))  # back on the twin
    assert not banner.isVisible()


def test_a_robot_that_never_answers_ends_the_start_with_the_reconnect_bar(qtbot, window, host):
    assert window.connect_to(LinkChoice(False, port="ksim://?robot_baud=38400", baud=9600))
    host.start()  # G,0,0 gets no answer: the run ends at once, in plain words
    window.frame()
    result = host.session.result
    assert result is not None and result.link_failed and "baud rate" in result.message
    assert window.link_banner.isVisible()
    assert "baud rate" in window.link_banner.text.text()


def test_export_experiment_writes_a_bundle_that_reruns_to_the_same_result(qtbot, window, host,
                                                                         tmp_path,
                                                                         monkeypatch):
    import json
    import zipfile

    from PySide6.QtWidgets import QFileDialog

    from exmor.session.bundle import read_bundle
    from exmor.session.experiment import build_session

    assert host.connect_twin(WORLDS / "one_obstacle.toml", seed=5)
    host.set_max_time(4)
    host.reset()
    edited = (RULES / "avoid.rules").read_text().replace("// Obstacle avoidance.",
                                                        "// Obstacle avoidance, edited.")
    assert host.apply_rules("avoid", edited, str(RULES / "avoid.rules")) == []
    host.start()
    qtbot.waitUntil(lambda: not host.runner.alive, timeout=WAIT_MS)
    live = host.session.result
    target = tmp_path / "class.zip"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(target), ""))
    window.file_menu.export.trigger()
    assert "exported the experiment" in window.status.currentMessage()
    with zipfile.ZipFile(target) as archive:
        assert b"edited" in archive.read("controllers/avoid.rules")  # what really ran
        assert json.loads(archive.read("result.json"))["ticks"] == live.ticks
    experiment = read_bundle(target, tmp_path / "unpacked")
    session = build_session(experiment)
    try:
        again = session.run()
    finally:
        session.close()
    assert (again.ticks, again.pose, again.outcome) == (live.ticks, live.pose, live.outcome)
