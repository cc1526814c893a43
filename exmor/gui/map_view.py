"""The map view: arena, robot, paths, sensor cones, goal and grid map, zoomable.

Everything the run reports lives in the start frame (x ahead of the start, y to its left);
the twin's arena lives in the world frame. The view draws in the world frame and places
the start frame at the twin's start pose, so the odometry drifting off the true path is
visible against the walls. On a real robot there is no arena: the view is the start frame.

The view never repaints per tick: the window hands it a snapshot at its frame rate. Every
painter call holds the GIL, which the control loop needs too, so a frame draws as little as
it can: what changes seldom (floor, arena, grid map, legend) is kept in cached images, the
paths grow in their own layer, and a frame only repaints the pixels around the robot's old
and new poses and the new path segments. The whole view is redrawn when the view moves or a
new map image arrives (a few times a second).
Mouse: click sets the goal, dragging from there sets its heading; right or middle drag
pans; the wheel zooms about the cursor; F (or the Fit action) fits the arena.
"""

from __future__ import annotations

import math
import time

from PySide6.QtCore import QPointF, QRect, QRectF, Qt, Signal
from PySide6.QtGui import QColor, QImage, QPainter, QRegion, QTransform
from PySide6.QtWidgets import QSizePolicy, QWidget

from exmor.behaviours.explore.level import Phase
from exmor.behaviours.percept import Goal, Pose
from exmor.body import KHEPERA_I, Body
from exmor.khepera.twin.world import World
from exmor.gui import map_paint as paint
from exmor.gui.map_mouse import MAX_SCALE, MIN_SCALE, MapMouse
from exmor.gui.map_overlay import LEGEND_BACKING, MapOverlay
from exmor.gui.path_layer import PathLayer
from exmor.gui.previous_run import PreviousRun
from exmor.gui.runner import Snapshot

__all__ = ["BACKGROUND", "HINT", "LEGEND_BACKING", "MapView", "NOT_CONNECTED"]

BACKGROUND = QColor(226, 228, 232)
HINT = "click: goal · drag from it: goal heading · right-drag: pan · wheel: zoom · F: fit"
NOT_CONNECTED = "not connected: Connect… (Ctrl+K) chooses the twin or a robot"


class MapView(MapOverlay, MapMouse, QWidget):
    """Draws one session's state; emits `goal_picked` when the user sets a goal (its
    parts: the legend and scale bar in map_overlay.py, the mouse and keys in
    map_mouse.py)."""

    goal_picked = Signal(object)  # a Goal in the start frame
    hint = HINT  # the mouse and keys, bottom right (a view that sets no goal says less)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.setMinimumSize(320, 240)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setMouseTracking(False)
        self.world: World | None = None
        self.connected = True  # False: no session, nothing of an earlier one is drawn
        self.start: tuple[float, float, float] | None = None  # start frame in the world
        self.body: Body = KHEPERA_I
        self.snapshot: Snapshot | None = None
        self.goal: Goal | None = None
        self.goal_active = False
        self.goal_tolerance = 10.0
        self.near_mm = 30.0
        self._scale = 1.0
        self._centre = QPointF(0, 0)
        self._auto_fit = True
        self._press: tuple[QPointF, QPointF] | None = None  # (widget pos, start-frame pos)
        self._drag_to: QPointF | None = None
        self._pan_from: QPointF | None = None
        self.paths = PathLayer([(paint.TRUE_COLOUR, 2.2), (paint.ODOMETRY_COLOUR, 1.4)])
        self.previous: PreviousRun | None = None  # the run before this one
        self.show_previous = True  # View ▸ Previous run
        self._previous_path = PathLayer([(paint.PREVIOUS_COLOUR, paint.PREVIOUS_WIDTH)])
        self._map_source: object = None
        self._map_image: QImage | None = None
        self._base: QImage | None = None  # floor, arena, grid map, start
        self._base_key: tuple | None = None
        self._overlay: QImage | None = None  # legend, scale bar, hint
        self._overlay_key: tuple | None = None
        self._dirty: QRect | None = None  # where the moving things were last drawn
        self._path_lengths: tuple[int, int] = (0, 0)
        self.full_repaints = 0  # how often the whole view was redrawn (for tests)
        self._paint_cost = 0.0  # processor seconds spent painting since last asked

    # -- what to draw -------------------------------------------------------------

    def set_scene(self, world: World | None, start: tuple[float, float, float] | None,
                  body: Body = KHEPERA_I) -> None:
        """A new session: its arena (None on a robot) and where its start frame lies."""
        self.world, self.start, self.body = world, start, body
        self.connected = True
        self.snapshot = None
        self.paths.invalidate()
        self._auto_fit = True
        self.fit()

    def set_disconnected(self) -> None:
        """No session (a connection failed): no arena, robot, path or goal of an earlier
        session stays on the map, only a word on how to connect."""
        self.world = self.start = self.snapshot = None
        self.connected = False
        self.paths.invalidate()
        self.update()

    def set_previous(self, run: PreviousRun | None) -> None:
        """The run to draw faded under this one (None: none)."""
        if run is not self.previous:
            self.previous = run
            self._previous_path.invalidate()
            self.update()

    def set_show_previous(self, show: bool) -> None:
        self.show_previous = show
        self.update()

    def previous_shown(self) -> bool:
        """Whether the previous run is on the map: kept, not hidden, and run in this arena
        (a path through another world's walls would compare nothing)."""
        run = self.previous
        return (self.connected and self.show_previous and run is not None
                and run.world == self.world)

    def set_start(self, start: tuple[float, float, float] | None) -> None:
        if start != self.start:
            self.start = start
            self.update()

    def set_snapshot(self, snapshot: Snapshot | None) -> None:
        previous = self.snapshot
        self.snapshot = snapshot
        if self.world is None and self._auto_fit:
            self.fit()  # on a robot there is no arena: keep the whole path in view
        if (previous is None or snapshot is None or self._base_key != self._layer_key()
                or snapshot.map_image is not previous.map_image
                or snapshot.exploration is not previous.exploration):
            self.update()
            return
        region = QRegion(self._moving_rect(snapshot))
        if self._dirty is not None:
            region += self._dirty
        region += self._new_path_rect(snapshot)
        self.update(region)

    def set_goal(self, goal: Goal | None, *, active: bool, tolerance: float) -> None:
        self.goal, self.goal_active, self.goal_tolerance = goal, active, tolerance
        self.update()

    # -- coordinates ----------------------------------------------------------------

    def scene_transform(self) -> QTransform:
        """World (or, on a robot, start-frame) millimetres to widget pixels, y up."""
        s = self._scale
        cx, cy = self._centre.x(), self._centre.y()
        return QTransform(s, 0, 0, -s, self.width() / 2 - s * cx, self.height() / 2 + s * cy)

    def start_transform(self) -> QTransform:
        """Start frame to world frame (identity without an arena)."""
        return self._placed(self.start)

    def _previous_transform(self) -> QTransform:
        """The previous run's start frame to widget pixels (its start may lie elsewhere)."""
        run = self.previous
        return self._placed(run.start if run is not None else None) * self.scene_transform()

    def _placed(self, start: tuple[float, float, float] | None) -> QTransform:
        """A start frame to the world frame, for a start pose in the world (x, y mm,
        heading rad); identity without an arena or a start."""
        t = QTransform()
        if start is not None and self.world is not None:
            x, y, heading = start
            t.translate(x, y)
            t.rotate(math.degrees(heading))
        return t

    def widget_point(self, x: float, y: float) -> QPointF:
        """Where a start-frame point appears in the widget."""
        return (self.start_transform() * self.scene_transform()).map(QPointF(x, y))

    def start_point(self, pos: QPointF) -> QPointF:
        """The start-frame point under a widget position."""
        inverse, _ = (self.start_transform() * self.scene_transform()).inverted()
        return inverse.map(pos)

    def fit(self) -> None:
        """Show the whole arena (or, on a robot, everything drawn so far)."""
        rect = self._bounds()
        if rect.width() <= 0 or self.width() <= 0:
            return
        margin = 1.08
        self._scale = min(self.width() / (rect.width() * margin),
                          self.height() / (rect.height() * margin))
        self._scale = min(max(self._scale, MIN_SCALE), MAX_SCALE)
        self._centre = rect.center()
        self.update()

    def _bounds(self) -> QRectF:
        if self.world is not None:
            return QRectF(0, 0, self.world.width, self.world.height)
        xs, ys = [0.0], [0.0]
        snap = self.snapshot
        if snap is not None:
            for x, y in snap.odometry_path:
                xs.append(x)
                ys.append(y)
        if self.goal is not None:
            xs.append(self.goal.x)
            ys.append(self.goal.y)
        if self.previous_shown():
            for x, y in self.previous.path:
                xs.append(x)
                ys.append(y)
        rect = QRectF(QPointF(min(xs), min(ys)), QPointF(max(xs), max(ys)))
        grow = max(0.0, 400.0 - min(rect.width(), rect.height())) / 2 + 60.0
        return rect.adjusted(-grow, -grow, grow, grow)

    # -- painting -------------------------------------------------------------------

    def paintEvent(self, event) -> None:  # noqa: N802 - Qt's name
        """Cached layers, then the moving things; Qt clips it all to the dirty region."""
        started = time.thread_time()
        if event.rect() == self.rect():
            self.full_repaints += 1
        painter = QPainter(self)
        if not self.connected:
            self._paint_not_connected(painter)
            painter.end()
            return
        painter.drawImage(0, 0, self._base_layer())
        snap = self.snapshot
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        if self.previous_shown():
            self._paint_previous(painter)
        transform = self.start_transform() * self.scene_transform()
        if snap is not None:
            layer = self.paths.render(self.size(), self.devicePixelRatioF(), transform,
                                      (snap.true_path, snap.odometry_path))
            painter.drawImage(0, 0, layer)
            self._path_lengths = (len(snap.true_path), len(snap.odometry_path))
        painter.setTransform(transform)
        self._paint_moving(painter)
        painter.resetTransform()
        painter.drawImage(0, 0, self._overlay_layer())
        painter.end()
        self._dirty = self._moving_rect(snap)
        self._paint_cost += time.thread_time() - started

    def _paint_not_connected(self, painter: QPainter) -> None:
        painter.fillRect(self.rect(), BACKGROUND)
        painter.setPen(QColor(90, 90, 90))
        painter.drawText(self.rect(), Qt.AlignmentFlag.AlignCenter, NOT_CONNECTED)

    def _paint_previous(self, painter: QPainter) -> None:
        """The previous run's path (a cached layer) and a faded robot where it ended."""
        run = self.previous
        transform = self._previous_transform()
        layer = self._previous_path.render(self.size(), self.devicePixelRatioF(), transform,
                                           (run.path,))
        painter.drawImage(0, 0, layer)
        if run.end is not None:
            painter.setTransform(transform)
            paint.draw_robot(painter, run.end, self.body.radius, paint.PREVIOUS_COLOUR,
                             dashed=True, fill_alpha=25)
            painter.resetTransform()

    def take_paint_cost(self) -> float:
        """Processor seconds spent painting since the last call (for the frame pacer)."""
        cost, self._paint_cost = self._paint_cost, 0.0
        return cost

    # -- cached layers ----------------------------------------------------------------

    def _layer_key(self) -> tuple:
        snap = self.snapshot
        image = snap.map_image if snap is not None else None
        exploration = snap.exploration if snap is not None else None
        return (self.width(), self.height(), self.devicePixelRatioF(), self.scene_transform(),
                self.start, id(self.world), id(image), id(exploration))

    def _new_image(self) -> QImage:
        ratio = self.devicePixelRatioF()
        image = QImage(max(1, int(self.width() * ratio)), max(1, int(self.height() * ratio)),
                       QImage.Format.Format_ARGB32_Premultiplied)
        image.setDevicePixelRatio(ratio)
        return image

    def _base_layer(self) -> QImage:
        """Floor, arena, grid map and start mark: redrawn only when one of them changes."""
        key = self._layer_key()
        if self._base is not None and key == self._base_key:
            return self._base
        image = self._new_image()
        image.fill(BACKGROUND)
        painter = QPainter(image)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        scene = self.scene_transform()
        snap = self.snapshot
        grid = snap.map_image if snap is not None else None
        if self.world is not None:
            painter.setTransform(scene)
            paint.draw_arena(painter, self.world, under_map=grid is not None)
        painter.setTransform(self.start_transform() * scene)
        if grid is not None:
            if grid is not self._map_source:
                self._map_source = grid
                self._map_image = paint.map_qimage(grid.prob)
            paint.draw_map_image(painter, self._map_image, grid.x0, grid.y0, grid.cell)
            if self.world is not None:  # the truth over the belief
                painter.setTransform(scene)
                paint.draw_obstacle_outlines(painter, self.world)
                painter.setTransform(self.start_transform() * scene)
        exploration = snap.exploration if snap is not None else None
        if exploration is not None and exploration.sectors is not None:
            done = exploration.phase is Phase.DONE  # nothing is headed for any more
            paint.draw_sectors(painter, exploration.sectors,
                               None if done else exploration.target)
        paint.draw_start(painter)
        painter.end()
        self._base, self._base_key = image, key
        return image

    def _overlay_layer(self) -> QImage:
        """Legend, scale bar and hint, on a transparent image."""
        key = (self.width(), self.height(), self.devicePixelRatioF(), self._scale,
               self.world is None, self._exploring(),
               self.previous.label if self.previous_shown() else None)
        if self._overlay is not None and key == self._overlay_key:
            return self._overlay
        image = self._new_image()
        image.fill(Qt.GlobalColor.transparent)
        painter = QPainter(image)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        self._paint_overlay(painter)
        painter.end()
        self._overlay, self._overlay_key = image, key
        return image

    def _exploring(self) -> bool:
        snap = self.snapshot
        return snap is not None and snap.exploration is not None

    # -- what moves -----------------------------------------------------------------

    def _moving_rect(self, snap: Snapshot | None) -> QRect:
        """The widget pixels the robot, its cones and the goal cover (with a margin)."""
        reach = self.body.radius + paint.CONE_REACH_MM + 8.0
        transform = self.start_transform() * self.scene_transform()
        rect = QRectF()
        record = snap.record if snap is not None else None
        poses = [Pose()] if record is None else [p for p in (record.pose, record.true_pose)
                                                 if p is not None]
        for pose in poses:
            rect = rect.united(transform.mapRect(QRectF(pose.x - reach, pose.y - reach,
                                                        2 * reach, 2 * reach)))
        if self.goal is not None:
            ring = max(self.goal_tolerance, 5.0 / self._scale)
            r = max(40.0, 3 * ring) * 1.3  # the heading arrow is the farthest part
            rect = rect.united(transform.mapRect(QRectF(self.goal.x - r, self.goal.y - r,
                                                        2 * r, 2 * r)))
        return rect.toAlignedRect().adjusted(-4, -4, 4, 4)

    def _new_path_rect(self, snap: Snapshot) -> QRect:
        """The widget pixels the path points added since the last paint cover."""
        points = []
        for path, drawn in zip((snap.true_path, snap.odometry_path), self._path_lengths):
            points += path[max(drawn - 1, 0):]
        if not points:
            return QRect()
        xs = [x for x, _ in points]
        ys = [y for _, y in points]
        box = QRectF(QPointF(min(xs), min(ys)), QPointF(max(xs), max(ys)))
        transform = self.start_transform() * self.scene_transform()
        return transform.mapRect(box).toAlignedRect().adjusted(-4, -4, 4, 4)

    def _paint_moving(self, painter: QPainter) -> None:
        snap = self.snapshot
        if self.goal is not None:
            paint.draw_goal(painter, self.goal, self.goal_tolerance, active=self.goal_active,
                            min_radius=5.0 / self._scale)
        record = snap.record if snap is not None else None
        radius = self.body.radius
        if record is not None:
            seeing = record.true_pose or record.pose
            paint.draw_cones(painter, seeing, record.distances, self.body, self.near_mm)
            if record.true_pose is not None:
                paint.draw_robot(painter, record.true_pose, radius, paint.TRUE_COLOUR)
            paint.draw_robot(painter, record.pose, radius, paint.ODOMETRY_COLOUR,
                             dashed=True, fill_alpha=0)
        else:
            paint.draw_robot(painter, Pose(), radius, paint.TRUE_COLOUR
                             if self.world is not None else paint.ODOMETRY_COLOUR)
        if self._press is not None and self._drag_to is not None:
            origin = self._press[1]
            heading = math.atan2(self._drag_to.y() - origin.y(), self._drag_to.x() - origin.x())
            paint.draw_arrow(painter, origin.x(), origin.y(), heading, 40.0, paint.GOAL_COLOUR)
