"""The previous run, drawn faded under the current one: what did the edit change?"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from exmor.behaviours.percept import Goal
from tests.gui.conftest import RULES, WAIT_MS, WORLDS, run_until

pytestmark = pytest.mark.gui

def purple(window) -> int:
    """How many of the previous run's path points, away from the robot standing at the
    start now, show the faded purple band on the map (the floor there is grey-white)."""
    run = window.host.previous_run
    if run is None:
        return 0
    view = window.map_view
    image = view.grab().toImage()
    session = window.host.session
    now = list(session.true_path) if session is not None else []
    pose = session.last.pose if session is not None and session.last else None
    here = (pose.x, pose.y) if pose is not None else (0.0, 0.0)
    seen = 0
    for x, y in run.path[::4]:
        if (x - here[0]) ** 2 + (y - here[1]) ** 2 < 70.0 ** 2 or any(
                (x - a) ** 2 + (y - b) ** 2 < 8.0 ** 2 for a, b in now):
            continue  # the robot and its cones, or this run's own path, lie over it
        colour = image.pixelColor(view.widget_point(x, y).toPoint())
        seen += colour.blue() - colour.green() > 30 and colour.red() - colour.green() > 20
    return seen


def finish_a_run(qtbot, host, n: int = 120) -> None:
    run_until(qtbot, host, n)
    host.stop()
    qtbot.waitUntil(lambda: not host.runner.alive, timeout=WAIT_MS)


def test_the_run_before_is_drawn_faded_with_its_own_legend_entry(qtbot, window, host):
    finish_a_run(qtbot, host)
    first_path = list(host.session.true_path)
    window.frame()
    assert host.previous_run is None  # one run: nothing to compare
    # the new run drives the same path: in real time it is paused a tick or two after the
    # fifth, as fast as possible it ran on over the old path on a loaded machine
    host.set_rate(1.0)
    window.controls.start.trigger()  # a new run from the start
    qtbot.waitUntil(lambda: host.session.ticks > 5, timeout=WAIT_MS)
    host.pause()
    previous = host.previous_run
    assert previous is not None and list(previous.path) == first_path
    assert previous.label.startswith("previous run: avoid.rules, ")
    assert "stopped" in previous.label
    window.frame()
    view = window.map_view
    assert view.previous_shown()
    assert purple(window) > 10
    assert previous.label in view._overlay_key  # the legend names it


def test_the_previous_run_can_be_hidden_and_forgotten(qtbot, window, host):
    finish_a_run(qtbot, host)
    window.controls.reset.trigger()
    window.frame()
    assert purple(window) > 10
    toggle, forget = window.previous_run.toggle, window.previous_run.forget
    assert toggle.isChecked() and forget.isEnabled()
    toggle.trigger()  # View ▸ Previous run, off
    window.frame()
    assert purple(window) == 0 and host.previous_run is not None
    toggle.trigger()
    window.frame()
    assert purple(window) > 10
    forget.trigger()  # View ▸ Forget previous run
    window.frame()
    assert host.previous_run is None and purple(window) == 0
    assert not forget.isEnabled()


def test_a_reset_before_start_keeps_the_run_to_compare_with(qtbot, window, host):
    finish_a_run(qtbot, host)
    window.controls.reset.trigger()
    kept = host.previous_run
    window.controls.reset.trigger()  # nothing ran in between
    assert host.previous_run is kept


def test_an_edit_is_named_in_the_previous_runs_label(qtbot, window, host):
    text = window.editor.text if window.editor.level == "avoid" else None
    assert text is not None
    assert not any(d.is_error for d in host.apply_rules("avoid", text, "avoid.rules"))
    finish_a_run(qtbot, host)
    window.controls.reset.trigger()
    assert host.previous_run.label.startswith("previous run: avoid.rules (edited), ")


def test_a_run_in_another_world_is_not_drawn_over_this_one(qtbot, window, host):
    finish_a_run(qtbot, host)
    assert host.connect_twin(WORLDS / "several_obstacles.toml")
    window.frame()
    assert host.previous_run is not None  # kept, but it ran elsewhere
    assert not window.map_view.previous_shown() and purple(window) == 0


def test_screenshot_of_an_edit_compared_with_the_run_before(qtbot, window, host, tmp_path):
    """docs/images/previous_run.png (with EXMOR_SCREENSHOTS=docs/images): the goal rules
    shipped with ExmoR, then the paper's Figure 7a applied in the editor."""
    folder = Path(os.environ.get("EXMOR_SCREENSHOTS") or tmp_path)
    assert host.connect_twin(WORLDS / "several_obstacles.toml")
    assert host.set_level("goal")
    assert host.set_goal(Goal(330.0, -300.0)) is None
    host.start()
    qtbot.waitUntil(lambda: not host.runner.alive, timeout=30_000)
    assert host.session.result.outcome.value == "goal_reached"
    window.controls.reset.trigger()
    text = (RULES / "fig7a_turn_then_go.rules").read_text()
    assert not host.apply_rules("goal", text, "fig7a_turn_then_go.rules")
    host.start()
    qtbot.waitUntil(lambda: not host.runner.alive, timeout=30_000)
    window.frame()
    assert host.previous_run.label == "previous run: goal.rules, 25.9 s, goal reached"
    image = window.map_view.grab()
    assert image.save(str(folder / "previous_run.png"))
