"""The map view and the goal: clicking, dragging, typing; zoom, pan, fit; the grid map."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QFileDialog

from exmor.behaviours.percept import Goal
from exmor.gui.map_paint import map_qimage
from exmor.maps.base import MapImage
from exmor.session.session import State
from tests.gui.conftest import WAIT_MS, WORLDS, run_until

pytestmark = pytest.mark.gui


def at(view, x: float, y: float) -> QPoint:
    return view.widget_point(x, y).toPoint()


def test_a_click_on_the_map_sets_the_goal(qtbot, window, host):
    assert host.set_level("goal")
    view = window.map_view
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=at(view, 200, 100))
    goal = host.goal
    assert goal.x == pytest.approx(200, abs=2) and goal.y == pytest.approx(100, abs=2)
    assert goal.heading_deg is None
    assert host.session.goal_level.goal == goal
    assert float(window.goal_panel.x.text()) == pytest.approx(goal.x)
    assert window.goal_panel.heading.text() == ""


def test_dragging_from_the_goal_sets_its_heading(qtbot, window, host):
    assert host.set_level("goal")
    view = window.map_view
    qtbot.mousePress(view, Qt.MouseButton.LeftButton, pos=at(view, 150, -100))
    qtbot.mouseMove(view, at(view, 150, -60))
    qtbot.mouseMove(view, at(view, 150, 0))  # towards +y: to the left of the start
    qtbot.mouseRelease(view, Qt.MouseButton.LeftButton, pos=at(view, 150, 0))
    goal = host.goal
    assert goal.x == pytest.approx(150, abs=2) and goal.y == pytest.approx(-100, abs=2)
    assert goal.heading_deg == pytest.approx(90, abs=3)


def test_a_goal_set_while_running_is_taken_over_at_once(qtbot, window, host):
    assert host.set_level("goal")
    run_until(qtbot, host, 5)
    window.goal_panel.x.setText("150")
    window.goal_panel.y.setText("-80")
    window.goal_panel.heading.setText("-45")
    qtbot.mouseClick(window.goal_panel.set_button, Qt.MouseButton.LeftButton)
    assert host.session.goal_level.goal == Goal(150.0, -80.0, -45.0)
    qtbot.waitUntil(lambda: host.state() is State.FINISHED, timeout=WAIT_MS)
    assert host.session.result.outcome.value == "goal_reached"


def test_a_typed_goal_is_checked_by_the_core(qtbot, window, host):
    panel = window.goal_panel
    before = host.goal
    panel.x.setText("ten")
    assert panel.submit() is None
    assert "not a number" in panel.problem.text()
    assert host.goal == before


def test_a_goal_typed_in_metres_is_set_and_the_panel_says_it_is_reached_at_once(window, host):
    assert host.set_level("goal")
    panel = window.goal_panel
    panel.x.setText("0.4")
    panel.y.setText("-0.3")
    assert panel.submit() == Goal(0.4, -0.3)
    assert "0.5 mm from the start" in panel.problem.text()
    assert "that goal is 400,-300" in panel.problem.text()
    panel.x.setText("400")
    panel.y.setText("-300")
    assert panel.submit() == Goal(400, -300) and panel.problem.text() == ""
    panel.x.setText("0")
    panel.y.setText("0")
    panel.heading.setText("90")  # a turn on the spot: a goal at the start that means something
    assert panel.submit() == Goal(0, 0, 90) and panel.problem.text() == ""


def test_a_decimal_comma_in_a_goal_field_is_refused_not_read_as_two_numbers(window, host):
    # the fields were joined with commas: X "400,5" and Y "-300" set the goal 400, 5, -300
    panel = window.goal_panel
    before = host.goal
    panel.x.setText("400,5")
    panel.y.setText("-300")
    assert panel.submit() is None and host.goal == before
    assert panel.problem.text() == ("X: '400,5' is not one number (a field holds one; numbers "
                                    "take a decimal point: 400.5)")
    panel.x.setText("400.5")
    assert panel.submit() == Goal(400.5, -300)


def test_zoom_pan_and_fit(qtbot, window):
    view = window.map_view
    view.fit()
    centre = QPointF(view.width() / 2, view.height() / 2)
    scale = view._scale
    qtbot.keyClick(view, Qt.Key.Key_Plus)
    assert view._scale == pytest.approx(scale * 1.15)
    view.zoom(2.0, about=centre + QPointF(50, 0))
    start = view.start_point(centre)
    qtbot.mousePress(view, Qt.MouseButton.RightButton, pos=centre.toPoint())
    qtbot.mouseMove(view, (centre + QPointF(40, 0)).toPoint())
    qtbot.mouseRelease(view, Qt.MouseButton.RightButton, pos=(centre + QPointF(40, 0)).toPoint())
    assert view.start_point(centre) != start  # panned
    qtbot.keyClick(view, Qt.Key.Key_F)
    assert view._scale == pytest.approx(scale)
    box = (view.widget_point(0, 0), view.widget_point(300, -200))
    for p in box:
        assert 0 <= p.x() <= view.width() and 0 <= p.y() <= view.height()


def test_the_start_frame_sits_at_the_twins_start_pose(qtbot, window, host):
    """Odometry's (0, 0) is drawn where the twin starts; x ahead is the world's +y."""
    host.connect_twin(WORLDS / "one_obstacle.toml")
    view = window.map_view
    origin = view.widget_point(0, 0)
    world = view.scene_transform().map(QPointF(60, 60))
    assert origin.x() == pytest.approx(world.x(), abs=0.5)
    assert origin.y() == pytest.approx(world.y(), abs=0.5)
    ahead = view.widget_point(100, 0)  # 100 mm ahead: up on the screen
    assert ahead.y() < origin.y() and ahead.x() == pytest.approx(origin.x(), abs=0.5)


def test_the_view_draws_a_running_session(qtbot, window, host):
    host.connect_twin(WORLDS / "several_obstacles.toml")
    run_until(qtbot, host, 60)
    qtbot.waitUntil(lambda: window.map_view.snapshot is not None
                    and window.map_view.snapshot.ticks >= 60, timeout=WAIT_MS)
    image = window.map_view.grab().toImage()
    assert not image.isNull()
    layer = window.map_view.paths.image
    pixels = np.frombuffer(layer.constBits(), np.uint8).reshape(layer.height(), -1, 4)
    assert (pixels[..., 3] > 0).sum() > 100  # the paths were drawn into their layer


def test_the_grid_map_is_drawn_and_saved_when_mapping_is_on(qtbot, window, host, tmp_path,
                                                            monkeypatch):
    assert host.connect_twin(WORLDS / "one_obstacle.toml")
    assert host.set_mapping("elfes")
    run_until(qtbot, host, 150)
    qtbot.waitUntil(lambda: window.map_view.snapshot is not None
                    and window.map_view.snapshot.map_image is not None, timeout=WAIT_MS)
    image = window.map_view.snapshot.map_image
    assert (image.prob > 0.5).any() and (image.prob < 0.5).any()  # walls and free space
    window.map_view.grab()
    assert window.map_view._map_image is not None
    target = tmp_path / "map.png"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(target), ""))
    window.file_menu.save_map.trigger()
    assert target.read_bytes().startswith(b"\x89PNG")
    saved = QImage(str(target))
    assert saved.width() > 50 and saved.height() > 50


def test_save_map_is_disabled_with_a_reason_without_a_map(qtbot, window, host):
    window.frame()
    action = window.file_menu.save_map
    assert host.session.map_sink is None
    assert not action.isEnabled() and "no map" in action.toolTip()


def test_map_images_are_dark_where_occupied_and_transparent_where_unknown():
    prob = np.array([[0.0, 0.5, 1.0]])
    image = map_qimage(prob)
    free, unknown, occupied = (image.pixelColor(i, 0) for i in range(3))
    assert unknown.alpha() == 0
    assert occupied.lightness() < 60 and occupied.alpha() > 200
    assert free.lightness() > 200 and free.alpha() > 200


def test_heading_is_drawn_counter_clockwise(qtbot, window):
    view = window.map_view
    origin = view.widget_point(0, 0)
    left = view.widget_point(0, 50)  # y is to the left of the start
    right_of_screen = view.widget_point(50, 0)
    # on the twin the start faces up the screen, so its left is the screen's left
    assert math.isclose(right_of_screen.x(), origin.x(), abs_tol=0.5)
    assert left.x() < origin.x()


def test_choosing_a_map_method_builds_a_real_grid_map_as_the_robot_runs(qtbot, window, host):
    panel = window.levels
    index = panel.mapping.findData("borenstein-koren")
    panel.mapping.setCurrentIndex(index)
    panel.mapping.activated.emit(index)
    sink = host.session.map_sink
    assert sink is not None and sink.grid_map.method == "borenstein-koren"
    run_until(qtbot, host, 40)
    assert sink.grid_map.updates >= 40
    assert window.file_menu.save_map.isEnabled()
    off = panel.mapping.findData(None)
    host.stop()
    qtbot.waitUntil(lambda: host.state() is State.FINISHED, timeout=WAIT_MS)
    panel.mapping.setCurrentIndex(off)
    panel.mapping.activated.emit(off)
    assert host.session.map_sink is None


def test_save_screenshot_writes_a_picture_of_the_window(qtbot, window, host, tmp_path,
                                                        monkeypatch):
    for target in (tmp_path / "window.png", tmp_path / "no-suffix"):  # PNG either way
        monkeypatch.setattr(QFileDialog, "getSaveFileName",
                            lambda *a, **k: (str(target), ""))
        window.file_menu.save_screenshot.trigger()
        picture = QImage(str(target), "PNG")
        assert (picture.width(), picture.height()) == (window.width(), window.height())
        assert picture.text("Software") == "ExmoR"  # so `--screenshot` may replace it


def test_an_exploration_draws_its_sectors_with_their_states(qtbot, window, host):
    assert host.connect_twin(WORLDS / "empty.toml", ideal=True)
    assert host.set_level("explore")
    host.start()
    qtbot.waitUntil(lambda: not host.runner.alive, timeout=30_000)
    assert host.session.result.outcome.value == "explored"
    window.frame()
    snap = window.map_view.snapshot
    picture = snap.exploration.sectors
    assert picture is not None and picture.counts()["unmarked"] == 0
    assert window.map_view.goal is None  # the exploration sets its own goals
    image = window.map_view.grab().toImage()
    view = window.map_view
    free = next((i, j) for j, row in enumerate(picture.states)
                for i, state in enumerate(row) if state.value == "free")
    cx = picture.x0 + (free[0] + 0.5) * picture.size
    cy = picture.y0 + (free[1] + 0.25) * picture.size  # off the path through its centre
    colour = image.pixelColor(view.widget_point(cx, cy).toPoint())
    assert colour.green() > colour.red() and colour.green() > colour.blue()  # green: free


def test_the_goal_level_without_a_chosen_world_runs_in_the_open_arena(host):
    assert host.set_level("goal")
    assert host.session.link.world.name == "open arena"
    assert host.set_level("forward")
    assert host.session.link.world.name == "empty box"


def test_a_click_outside_the_arena_is_refused_with_a_message(qtbot, window, host):
    assert host.set_level("goal")
    before = host.goal
    view = window.map_view
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=at(view, 730, 0))  # 30 mm beyond
    assert host.goal == before
    assert host.session.goal_level.goal == before
    assert "goal refused" in window.status.error.text()
    assert "outside the arena 'open arena'" in window.status.error.text()


def test_a_typed_goal_on_an_obstacle_is_refused_in_the_panel(qtbot, window, host):
    assert host.connect_twin(WORLDS / "one_obstacle.toml")
    assert host.set_level("goal")
    world = host.session.link.world
    x0, y0, h0 = host.session.start_world_pose
    left, bottom, right, top = world.obstacles[0].bounds()
    dx, dy = (left + right) / 2 - x0, (bottom + top) / 2 - y0
    gx = math.cos(h0) * dx + math.sin(h0) * dy
    gy = -math.sin(h0) * dx + math.cos(h0) * dy
    before = host.goal
    window.goal_panel.x.setText(f"{gx:.0f}")
    window.goal_panel.y.setText(f"{gy:.0f}")
    window.goal_panel.heading.setText("")
    qtbot.mouseClick(window.goal_panel.set_button, Qt.MouseButton.LeftButton)
    assert host.goal == before
    assert "would overlap obstacle[0]" in window.goal_panel.problem.text()


def test_a_run_towards_a_refused_goal_does_not_start(qtbot, window, host):
    assert host.set_level("goal")
    assert host.set_goal(Goal(600.0, 0.0)) is None  # fine in the open arena
    assert host.connect_twin(WORLDS / "one_obstacle.toml")  # the goal lies beyond its walls
    assert "outside the arena" in window.status.error.text()
    host.start()
    assert host.state() is State.IDLE
    assert "not started" in window.status.error.text()


def test_obstacles_stay_visible_over_a_confident_grid_map(qtbot, window, host):
    # a map sure that the box's place is free floor would hide the box under white cells:
    # its true outline is drawn over the map, so belief and truth can be compared
    assert host.connect_twin(WORLDS / "one_obstacle.toml")  # a box x 200-400, y 150-300
    assert host.set_mapping("elfes")
    run_until(qtbot, host, 2)
    qtbot.waitUntil(lambda: window.map_view.snapshot is not None, timeout=WAIT_MS)
    view = window.map_view
    everywhere_free = MapImage(np.zeros((300, 300)), -1500.0, -1500.0, 10.0)
    view.set_snapshot(dataclasses.replace(view.snapshot, map_image=everywhere_free))
    image = view.grab().toImage()

    def darkest(x: float, y: float) -> int:  # world mm; the darkest pixel within 2 px
        p = view.scene_transform().map(QPointF(x, y)).toPoint()
        return min(image.pixelColor(p.x() + dx, p.y() + dy).lightness()
                   for dx in range(-2, 3) for dy in range(-2, 3))

    inside = darkest(300, 225)
    assert inside > 200  # the confident free cells cover the box's fill
    assert darkest(200, 225) < inside - 60  # but not its left edge
    assert darkest(300, 150) < inside - 60  # nor its lower one
