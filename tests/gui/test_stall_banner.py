"""The window says in plain words that the robot is stuck, and the escape is a switch."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from exmor.behaviours.percept import Goal
from exmor.gui.options_dialog import OptionsDialog
from exmor.session.options import load_options
from exmor.session.session import State
from tests.gui.conftest import WORLDS

pytestmark = pytest.mark.gui


def no_escape(host) -> None:
    options = host.options
    host.apply_options(options.replace(goal=options.goal.replace(escape=False)))


def test_the_banner_says_where_the_robot_is_stuck_while_it_lasts_and_lists_it_after(
        qtbot, window, host, tmp_path):
    assert host.connect_twin(WORLDS / "several_obstacles.toml")
    assert host.set_level("goal")
    no_escape(host)
    host.set_goal(Goal(330.0, -420.0))
    host.set_max_time(25.0)
    host.set_rate(5.0)  # the stall lasts some 2 s of the run: 0.4 s to see the banner in
    banner = window.stall_banner
    assert not banner.isVisible()
    host.start()
    qtbot.waitUntil(lambda: banner.isVisible(), timeout=20_000)
    text = banner.text.text()
    assert "Stuck at the triangle (obstacle[2]) for " in text
    assert "goal rule 2 and avoid rule 2 alternate" in text
    shots = Path(os.environ.get("EXMOR_SCREENSHOTS") or tmp_path)  # as test_screenshots.py
    assert window.grab().save(str(shots / "stall_banner.png"))
    host.set_rate(None)  # seen: the rest of the run as fast as possible, as a user may
    qtbot.waitUntil(lambda: host.state() is State.FINISHED, timeout=30_000)
    window.frame()
    qtbot.waitUntil(lambda: "This run was stuck 1 time" in banner.text.text(), timeout=5_000)
    assert "at 2.2 s, stuck at the triangle (obstacle[2])" in banner.text.text()
    banner.dismiss.click()
    window.frame()
    assert not banner.isVisible()


def test_the_banner_stays_hidden_when_the_escape_gets_the_robot_out(qtbot, window, host):
    assert host.connect_twin(WORLDS / "several_obstacles.toml")
    assert host.set_level("goal")
    host.set_goal(Goal(330.0, -420.0))
    host.set_max_time(60.0)
    host.start()
    qtbot.waitUntil(lambda: host.state() is State.FINISHED, timeout=30_000)
    window.frame()
    assert host.session.result.outcome.value == "goal_reached"
    assert not window.stall_banner.isVisible()


def test_the_escape_is_a_switch_in_the_option_dialog(qtbot, host, options_path):
    assert host.set_level("goal")
    dialog = OptionsDialog(host)
    qtbot.addWidget(dialog)
    field = dialog.field("goal.escape")
    assert field.editor.isChecked() and "outline" in field.editor.toolTip()
    field.editor.setChecked(False)
    assert dialog.apply()
    assert host.options.goal.escape is False
    assert host.session.goal_level.escape.enabled is False  # applied live
    assert load_options(options_path).goal.escape is False  # saved
