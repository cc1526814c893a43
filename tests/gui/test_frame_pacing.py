"""Drawing cheaply: the frame pacer, path simplification, and partial repaints."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from exmor.behaviours.percept import Pose
from exmor.gui.frame_pacer import FramePacer
from exmor.gui.path_layer import _Trace, simplify
from tests.gui.conftest import run_until

pytestmark = pytest.mark.gui


def test_a_paced_loop_gets_thirty_frames_a_second_however_costly():
    pacer = FramePacer()
    pacer.record(0.02)
    assert pacer.interval(free_running=False) == pytest.approx(0.033)


def test_a_free_running_loop_gets_frames_spaced_by_their_cost():
    pacer = FramePacer(budget=0.02)
    for _ in range(50):
        pacer.record(0.008)  # 8 ms a frame: within 2 % only every 400 ms
    assert pacer.interval(free_running=True) == pytest.approx(0.4, rel=0.01)
    cheap = FramePacer()
    cheap.record(0.0001)
    assert cheap.interval(free_running=True) == pytest.approx(cheap.free_run_frame_s)
    dear = FramePacer()
    dear.record(1.0)
    assert dear.interval(free_running=True) == dear.slowest_s
    # the defaults: at most three frames a second while the loop runs free, at least two
    assert 1 / cheap.interval(free_running=True) <= 3.05
    assert 1 / dear.interval(free_running=True) >= 2


def test_text_panels_are_refreshed_at_most_ten_times_a_second_unless_forced():
    pacer = FramePacer()
    assert pacer.text_due(10.0)
    assert not pacer.text_due(10.05)
    assert pacer.text_due(10.05, force=True)
    assert pacer.text_due(10.16)


def _distance_to_polyline(point, line):
    px, py = point
    best = math.inf
    for (ax, ay), (bx, by) in zip(line, line[1:]):
        dx, dy = bx - ax, by - ay
        t = 0.0 if dx == dy == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy)
                                                   / (dx * dx + dy * dy)))
        best = min(best, math.hypot(px - ax - t * dx, py - ay - t * dy))
    return best


def _simplified(points, tolerance=0.4):
    trace = _Trace()
    simplify([(float(x), float(y)) for x, y in points], trace, tolerance)
    line = list(trace.kept)
    if trace.pending is not None and trace.pending != line[-1]:
        line.append(trace.pending)
    return line


def test_a_straight_stretch_becomes_one_segment():
    points = [(10 + 0.7 * i, 20 + 0.3 * i) for i in range(500)]
    line = _simplified(points)
    assert len(line) == 2
    assert line[0] == points[0] and line[-1] == points[-1]


def test_a_simplified_curve_stays_within_the_tolerance_of_every_point():
    t = np.linspace(0, 6 * math.pi, 3000)
    points = list(zip(300 + 120 * np.cos(t) * (1 + t / 30), 300 + 120 * np.sin(t)))
    line = _simplified(points, tolerance=0.4)
    assert len(line) < len(points) / 3  # far fewer segments to stroke
    worst = max(_distance_to_polyline(p, line) for p in points[::7])
    assert worst <= 0.4 + 1e-9


def test_turning_back_keeps_the_turning_point():
    points = [(float(i), 0.0) for i in range(20)] + [(float(19 - i), 0.0) for i in range(1, 10)]
    line = _simplified(points)
    assert (19.0, 0.0) in line and line[-1] == (10.0, 0.0)


def test_a_usual_frame_repaints_only_around_the_robot(qtbot, window, host):
    run_until(qtbot, host, 20)
    host.pause()
    window.frame()
    view = window.map_view
    view.repaint()
    snap = view.snapshot
    full = view.full_repaints
    pose = snap.record.pose
    moved = replace(snap.record, pose=Pose(pose.x + 30, pose.y, pose.heading),
                    true_pose=Pose(pose.x + 30, pose.y, pose.heading))
    view.set_snapshot(replace(snap, record=moved, version=snap.version + 1))
    qtbot.wait(50)  # let the asked-for repaint happen
    assert view.full_repaints == full  # only a region was redrawn
    image = view.grab().toImage()  # a fresh, complete picture: the robot is at its new place
    where = view.widget_point(pose.x + 30, pose.y).toPoint()
    colour = image.pixelColor(where)
    assert colour.green() > colour.red()  # the green true pose is drawn there


def test_an_open_window_lengthens_the_gil_switch_interval_and_closing_restores_it(qtbot,
                                                                                   host):
    import sys

    from exmor.gui.main_window import MainWindow
    from exmor.gui.switch_interval import WINDOW_SWITCH_INTERVAL_S

    before = sys.getswitchinterval()
    first, second = MainWindow(host), MainWindow(host)
    assert sys.getswitchinterval() == pytest.approx(WINDOW_SWITCH_INTERVAL_S)
    first.close()
    first.close()  # closing twice releases once
    assert sys.getswitchinterval() == pytest.approx(WINDOW_SWITCH_INTERVAL_S)
    second.close()
    assert sys.getswitchinterval() == pytest.approx(before)


def test_a_free_running_loop_pictures_its_map_every_two_seconds():
    pacer = FramePacer()
    assert pacer.map_interval(False, 0.25) == 0.25
    assert pacer.map_interval(True, 0.25) == 2.0


def test_simplify_maps_points_to_pixels_as_they_stream_by():
    t = np.linspace(0, 4 * math.pi, 800)
    mm = [(float(x), float(y)) for x, y in zip(200 * np.cos(t), 150 * np.sin(t))]
    to_pixels = (0.8, 0.0, 400.0, 0.0, -0.8, 300.0)  # 0.8 px a mm, y up, origin centred
    mapped, direct = _Trace(), _Trace()
    simplify(mm, mapped, 0.4, to_pixels)
    simplify([(0.8 * x + 400.0, -0.8 * y + 300.0) for x, y in mm], direct, 0.4)
    assert np.allclose(mapped.kept, direct.kept) and len(mapped.kept) == len(direct.kept)
    assert 10 < len(mapped.kept) < len(mm) / 3
