"""Picking the robot in the window: the connect dialog, `exmor gui --robot`, the status
bar that names the robot driven, the options dialog's robot tab, and an old replay."""

from __future__ import annotations

import json
import shutil

import pytest
from PySide6.QtCore import QTimer

from exmor import cli
from exmor.gui import app
from exmor.gui.connect_dialog import ConnectDialog, LinkChoice
from exmor.gui.options_dialog import OptionsDialog
from exmor.khepera.profiles import KHEPERA_2
from exmor.session.options import load_options
from exmor.session.replay import Recording
from tests.conftest import twin_on_pty
from tests.gui.conftest import WORLDS, run_until

pytestmark = pytest.mark.gui


def items(combo) -> list[str]:
    return [combo.itemText(i) for i in range(combo.count())]


def bauds(dialog: ConnectDialog) -> list[int]:
    return [dialog.baud.itemData(i) for i in range(dialog.baud.count())]


def test_the_connect_dialogs_robot_reaches_the_link_the_status_bar_and_the_log(
        qtbot, window, host, runs_dir):
    dialog = ConnectDialog(window.link_choice())
    qtbot.addWidget(dialog)
    assert items(dialog.robot) == ["Khepera I", "Khepera II", "e-puck"]
    assert dialog.robot.currentText() == "Khepera I"  # the options' robot.model
    dialog.robot.setCurrentIndex(dialog.robot.findText("Khepera II"))
    choice = dialog.choice()
    assert choice.twin and choice.robot == "khepera2"
    assert window.connect_to(choice)
    link = host.session.link
    assert link.robot.profile is KHEPERA_2 and link.twin.body.radius == 35.0
    assert window.map_view.body.radius == 35.0  # the robot is drawn at its size
    assert window.status.link.text() == "Khepera II twin: empty box (seed 0)"
    assert "Khepera II twin" in window.windowTitle()
    run_until(qtbot, host, 10)
    host.stop()
    qtbot.waitUntil(lambda: host.session.result is not None)
    sidecar = host.session.runlog.meta_path
    assert sidecar.parent == runs_dir
    settings = json.loads(sidecar.read_text())["settings"]
    assert settings["robot"] == {"model": "khepera2", "title": "Khepera II"}
    again = ConnectDialog(window.link_choice())  # the next time, the robot chosen is shown
    qtbot.addWidget(again)
    assert again.robot.currentText() == "Khepera II"


def test_the_connect_dialog_offers_the_bauds_the_robot_speaks(qtbot):
    dialog = ConnectDialog(LinkChoice(False, port="/dev/rfcomm0", baud=38400))
    qtbot.addWidget(dialog)
    assert bauds(dialog) == [9600, 19200, 38400] and dialog.baud.currentData() == 38400
    dialog.robot.setCurrentIndex(dialog.robot.findData("epuck"))
    assert bauds(dialog) == [115200]  # its Bluetooth or USB serial link
    dialog.robot.setCurrentIndex(dialog.robot.findData("khepera2"))
    assert bauds(dialog) == [9600, 19200, 38400, 57600, 115200]
    assert dialog.baud.currentData() == 115200  # the Khepera II speaks it too: it stays
    assert dialog.choice() == LinkChoice(False, port="/dev/rfcomm0", baud=115200,
                                         robot="khepera2")


def test_a_url_naming_another_robot_is_refused_with_both_robots_named(window, host):
    assert not window.connect_to(LinkChoice(False, port="ksim://?robot=khepera2",
                                            robot="khepera1"))
    assert host.session is None
    assert "ksim://?robot=khepera2 is a Khepera II twin, but the robot chosen is the " \
           "Khepera I" in window.status.error.toolTip()
    assert window.connect_to(LinkChoice(False, port="ksim://?robot=khepera2",
                                        robot="khepera2"))
    assert window.status.link.text() == "Khepera II twin: ksim://?robot=khepera2"


def test_the_status_bar_names_a_khepera_ii_on_a_serial_device(qtbot, window, host):
    with twin_on_pty("--robot", "khepera2") as (_, device):
        assert host.connect_port(device, 38400, robot="khepera2")
        assert window.status.link.text() == f"Khepera II on {device} at 38400 baud"
        run_until(qtbot, host, 5)
        host.close()


@pytest.mark.parametrize(("robot", "world", "status", "radius", "front_left"), [
    ("khepera2", "one_obstacle", "Khepera II twin: one obstacle", 35.0, "2 left 10°"),
    ("epuck", "empty", "e-puck twin: empty", 35.5, "2 left 17°")])
def test_exmor_gui_robot_opens_the_window_on_that_robots_twin(qtbot, tmp_path, monkeypatch,
                                                             robot, world, status, radius,
                                                             front_left):
    made = []
    real = app.make_window
    monkeypatch.setattr(app, "make_window", lambda args: made.append(real(args)) or made[-1])
    QTimer.singleShot(0, lambda: made[0].close())
    assert app.main(["--robot", robot, "--world", str(WORLDS / f"{world}.toml"),
                     "--options", str(tmp_path / "o.toml")]) == 0
    assert made[0].status.link.text().startswith(status)
    assert made[0].map_view.body.radius == radius  # the robot drawn is the robot driven
    assert made[0].sensors.table.item(2, 0).text() == front_left  # where its sensors look
    assert not (tmp_path / "o.toml").exists()  # --robot is for this window, not saved
    seen = []
    monkeypatch.setattr(app, "main", lambda argv=None: seen.append(argv) or 0)
    assert cli.main(["gui", "--robot", "khepera2"]) == 0  # `exmor gui` hands it on
    assert seen == [["--robot=khepera2"]]


def test_the_options_dialog_shows_the_model_and_what_0_means_for_it(qtbot, host,
                                                                    options_path):
    dialog = OptionsDialog(host)
    qtbot.addWidget(dialog)
    model, wheel_base = dialog.field("robot.model"), dialog.field("robot.wheel_base")
    assert items(model.editor) == ["Khepera I (khepera1)", "Khepera II (khepera2)",
                                   "e-puck (epuck)"]
    assert wheel_base.text() == "0"
    assert wheel_base.model_figure.text() == "0: the Khepera I's own, 53 mm"
    model.set_text("khepera2")
    assert wheel_base.model_figure.text() == "0: the Khepera II's own, 52 mm"
    assert dialog.field("robot.body_radius").model_figure.text() == \
        "0: the Khepera II's own, 35 mm"
    wheel_base.set_text("54")
    assert wheel_base.model_figure.text() == "0 would be the Khepera II's own, 52 mm"
    wheel_base.set_text("0")  # 0 is a value, not an empty field
    assert dialog.revalidate() == [] and dialog.ok_button.isEnabled()
    assert dialog.apply()
    saved = load_options(options_path).robot
    assert (saved.model, saved.wheel_base) == ("khepera2", 0)
    assert host.options.robot.body().radius == 35.0


def test_an_old_log_without_a_robot_replays_as_a_khepera_i(qtbot, tmp_path):
    from exmor.gui.replay_window import ReplayWindow
    from exmor.session.experiment import Experiment, build_session

    log = tmp_path / "new.csv"
    session = build_session(Experiment(level="avoid", world=WORLDS / "one_obstacle.toml",
                                       max_time=2, log_path=log))
    try:
        session.run()
    finally:
        session.close()
    old = tmp_path / "old.csv"
    shutil.copy(log, old)
    meta = json.loads(log.with_suffix(".json").read_text())
    del meta["settings"]["robot"]  # as a log written before robot models had
    toml = meta["settings"]["options_toml"]
    start, end = toml.index("[robot]"), toml.index("[link]")
    meta["settings"]["options_toml"] = toml[:start] + toml[end:]
    old.with_suffix(".json").write_text(json.dumps(meta))
    recording = Recording.load(old)
    assert recording.options.robot.model == "khepera1"
    window = ReplayWindow(recording)
    qtbot.addWidget(window)
    assert "on the Khepera I twin in one obstacle" in window.status.currentMessage()
    assert window.map_view.body.radius == 27.5
    window.show_index(len(recording.records) - 1)
