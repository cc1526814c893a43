"""The option dialog (checked on entry, saved, applied live) and the sensors panel."""

from __future__ import annotations

import math

import pytest

from exmor.body import SENSOR_NAMES
from exmor.gui.options_dialog import OptionsDialog
from exmor.gui.sensors_panel import named_band
from exmor.language import DEFAULT_NAMES
from exmor.session.options import load_options
from tests.gui.conftest import WAIT_MS, WORLDS, run_until

pytestmark = pytest.mark.gui


@pytest.fixture
def dialog(qtbot, host):
    dialog = OptionsDialog(host)
    qtbot.addWidget(dialog)
    return dialog


def test_an_out_of_range_setting_is_refused_with_its_range(dialog, host, options_path):
    field = dialog.field("motor.speed_limit")
    field.set_text("300")
    assert field.problem.isVisible() or field.problem.text()
    assert "1..127" in field.problem.text() and "pulses per 10 ms" in field.problem.text()
    assert not dialog.ok_button.isEnabled() and not dialog.apply_button.isEnabled()
    assert dialog.apply() is False
    assert host.options.motor.speed_limit == 20 and not options_path.exists()
    field.set_text("20.5")
    assert "whole number" in field.problem.text()
    field.set_text("30")
    assert field.problem.text() == "" and dialog.ok_button.isEnabled()


def test_an_out_of_range_named_value_is_refused_with_its_range(dialog):
    problem = dialog.names.set_value("ir", "close", "-5")
    assert "cannot be below 0" in problem and "at least 0 mm" in problem
    assert not dialog.ok_button.isEnabled()
    assert "names.ir.close" in dialog.names.message.text()
    assert dialog.names.set_value("light", "dark", "2000") is not None
    assert "0..1023" in dialog.names.problems()[-1]
    dialog.names.set_value("ir", "close", "45")
    dialog.names.set_value("light", "dark", "450")
    assert dialog.names.problems() == [] and dialog.ok_button.isEnabled()


def test_a_decimal_comma_is_refused_with_the_number_it_stands_for(dialog):
    problem = dialog.names.set_value("ir", "close", "4,5")
    assert "`4,5` is not a number (numbers take a decimal point: `4.5`)" in problem
    field = dialog.field("goal.distance_tolerance")
    field.set_text("7,5")
    assert field.problem.text().endswith("got \"7,5\" (numbers take a decimal point: `7.5`)")
    assert not dialog.ok_button.isEnabled()
    field.set_text("7.5")
    dialog.names.set_value("ir", "close", "45")
    assert field.problem.text() == "" and dialog.ok_button.isEnabled()


def test_a_named_value_is_applied_live_and_saved(qtbot, dialog, host, options_path):
    run_until(qtbot, host, 5)
    slot = host.controller("avoid").slot
    dialog.names.set_value("ir", "close", "42")
    assert dialog.apply()
    assert host.options.names.value("ir", "close") == 42
    assert slot.names.value("ir", "close") == 42  # the running program was re-bound
    assert host.runner.alive
    assert load_options(options_path).names.value("ir", "close") == 42  # saved
    run_until(qtbot, host, 5)


def test_settings_the_core_allows_are_applied_live(qtbot, dialog, host):
    assert host.set_level("goal")
    dialog.field("goal.distance_tolerance").set_text("25")
    dialog.field("motor.speed_limit").set_text("12")
    dialog.field("motor.forward_speed").set_text("fast")
    assert dialog.apply()
    assert host.session.goal_level.distance_tolerance == 25
    assert host.session.options.motor.speed_limit == 12
    forward = next(lv for lv in host.session.levels if lv.name == "forward")
    assert forward.speed == DEFAULT_NAMES.value("v", "fast")


def test_a_forward_speed_must_be_a_named_speed(dialog):
    field = dialog.field("motor.forward_speed")
    field.set_text("fsat")
    assert "did you mean \"fast\"" in field.problem.text()
    assert not dialog.ok_button.isEnabled()


def test_every_table_of_the_options_file_has_a_tab(dialog):
    titles = [dialog.tabs.tabText(i) for i in range(dialog.tabs.count())]
    assert titles == ["Named values", "Motor", "Goal", "Robot", "Link", "Control loop",
                      "Calibration", "Map", "Exploration"]
    assert dialog.field("sensors.profile").text() == "auto"
    assert dialog.field("link.baud").value() == 0  # the robot model's usual rate


def test_the_sensors_panel_shows_the_eight_sensors(qtbot, window, host):
    panel = window.sensors
    assert panel.table.rowCount() == 8
    assert [panel.cell(i, 0) for i in range(8)] == [f"{i} {n}" for i, n in
                                                   enumerate(SENSOR_NAMES)]
    run_until(qtbot, host, 20)
    qtbot.waitUntil(lambda: panel.cell(0, 1) != "–", timeout=WAIT_MS)
    record = host.session.last
    for i in range(8):
        assert panel.cell(i, 1).isdigit()
        assert panel.cell(i, 4).isdigit()
        band = panel.cell(i, 3)
        assert band == "nothing seen" or band.startswith(("<", "≥"))
    assert panel.level_label.text().startswith("level: ")
    assert record is not None


def test_the_named_band_is_the_smallest_name_the_distance_is_below():
    table = DEFAULT_NAMES.table("ir")
    assert named_band(45.0, table) == "< close"
    assert named_band(10.0, table) == "< touching"
    assert named_band(30.0, table) == "< close"  # 30 is not below near (30)
    assert named_band(65.0, table) == "≥ far"
    assert named_band(math.inf, table) == "nothing seen"


def test_a_calibration_profile_file_is_checked_on_entry(dialog, tmp_path):
    field = dialog.field("sensors.profile")
    field.set_text(str(tmp_path / "missing.toml"))
    assert "missing.toml" in field.problem.text()
    assert not dialog.ok_button.isEnabled()
    field.set_text("daylight")
    assert field.problem.text() == "" and dialog.ok_button.isEnabled()
    field.set_text("auto")  # the twin's world's light
    assert field.problem.text() == "" and dialog.ok_button.isEnabled()


def test_map_settings_are_checked_saved_and_used_by_the_next_map(qtbot, dialog, host,
                                                                 options_path):
    sensors = dialog.field("map.sensors")
    assert sensors.text() == "0, 1, 2, 3, 4, 5"
    sensors.set_text("0, 9")
    assert "sensor numbers 0..7" in sensors.problem.text()
    assert not dialog.ok_button.isEnabled()
    sensors.set_text("1, 2, 3, 4")
    dialog.field("map.cell").set_text("200")
    assert "0.5..100" in dialog.field("map.cell").problem.text()
    dialog.field("map.cell").set_text("10")
    dialog.field("map.storage").set_text("static")
    dialog.field("map.method").set_text("log-odds")
    assert dialog.apply()
    saved = load_options(options_path).map
    assert (saved.method, saved.storage, saved.cell, saved.sensors) == \
        ("log-odds", "static", 10.0, (1, 2, 3, 4))
    assert host.experiment.map is None  # settings alone do not switch mapping on
    assert host.set_mapping("log-odds")
    sink = host.session.map_sink
    assert sink.grid_map.cell == 10.0 and tuple(sink.sensors) == (1, 2, 3, 4)
    assert host.session.map_settings.storage == "static"
    assert host.set_mapping("elfes")  # the chooser's method becomes the options' method
    assert load_options(options_path).map.method == "elfes"
    assert host.session.map_settings.cell == 10.0


def test_the_window_is_told_when_the_calibration_was_measured_in_another_light(
        qtbot, host, tmp_path):
    daylight = tmp_path / "daylight.toml"
    daylight.write_text((WORLDS / "empty.toml").read_text().replace(
        'light = "darkness"', 'light = "daylight"'))
    messages: list[str] = []
    host.error.connect(messages.append)  # the status bar keeps it, its tooltip all of it
    assert host.connect_twin(daylight)  # auto: the daylight profile, nothing to say
    assert not [m for m in messages if m.startswith("warning:")]
    host.apply_options(host.options.replace(
        sensors=host.options.sensors.replace(profile="darkness")), save=False)
    assert host.connect_twin(daylight)
    assert "warning: IR calibration of darkness, a world lit by daylight" in \
        [m.splitlines()[0] for m in messages], messages
