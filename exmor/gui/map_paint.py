"""Drawing the map view's layers with QPainter, in millimetres.

Each function draws one thing in the painter's current coordinates: the arena in the
world frame, everything the run reports (poses, paths, goal, grid map) in the start frame.
The view sets the transforms; these functions only know shapes and colours. Pens are
cosmetic (their width is in pixels), so lines stay thin whatever the zoom.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QImage, QPainter, QPainterPath, QPen, QPolygonF

from exmor.behaviours.percept import Goal, Pose
from exmor.body import Body
from exmor.geometry import Circle
from exmor.khepera.twin.world import World

CONE_REACH_MM = 70.0
"""A cone is as long as its distance, clipped here (the IR sensors see to about 60 mm)."""
CONE_HALF_ANGLE_DEG = 12.0

FLOOR = QColor(246, 246, 242)
FLOOR_UNDER_MAP = QColor(214, 214, 210)
WALL = QColor(70, 70, 70)
OBSTACLE = QColor(150, 150, 150)
OUTLINE_OVER_MAP = QColor(90, 90, 90, 200)  # the obstacles' true outlines over a grid map
TRUE_COLOUR = QColor(20, 130, 60)  # the twin's true pose and path: solid green
ODOMETRY_COLOUR = QColor(30, 90, 220)  # the robot's belief: dashed blue
GOAL_COLOUR = QColor(210, 30, 30)
PREVIOUS_COLOUR = QColor(150, 60, 190, 110)  # the previous run: a wide, faded purple band
PREVIOUS_WIDTH = 5.0
CONE_SEEN = QColor(255, 140, 0)
CONE_NEAR = QColor(230, 30, 30)
CONE_NOTHING = QColor(120, 120, 120, 40)


def pen(colour: QColor, width: float = 1.5, style: Qt.PenStyle = Qt.PenStyle.SolidLine) -> QPen:
    p = QPen(colour, width, style)
    p.setCosmetic(True)
    p.setCapStyle(Qt.PenCapStyle.RoundCap)
    p.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
    return p


def draw_arena(painter: QPainter, world: World, *, under_map: bool = False) -> None:
    """The floor, the outer walls and every obstacle, in the world frame. Under a grid
    map the floor is darker, so that free (light) cells stand out from unknown ones."""
    painter.setPen(Qt.PenStyle.NoPen)
    painter.setBrush(FLOOR_UNDER_MAP if under_map else FLOOR)
    painter.drawRect(QRectF(0, 0, world.width, world.height))
    painter.setBrush(OBSTACLE)
    painter.setPen(pen(WALL, 1.0))
    _draw_obstacles(painter, world)
    painter.setBrush(Qt.BrushStyle.NoBrush)
    painter.setPen(pen(WALL, 4.0))
    painter.drawRect(QRectF(0, 0, world.width, world.height))


def _draw_obstacles(painter: QPainter, world: World) -> None:
    """Every obstacle with the painter's pen and brush, clipped to the arena as the twin
    sees them."""
    painter.save()
    painter.setClipRect(QRectF(0, 0, world.width, world.height))
    for obstacle in world.obstacles:
        shape = obstacle.primitive()
        if isinstance(shape, Circle):
            painter.drawEllipse(QPointF(shape.x, shape.y), shape.r, shape.r)
        else:
            painter.drawPolygon(QPolygonF([QPointF(x, y) for x, y in shape.points]))
    painter.restore()


def draw_obstacle_outlines(painter: QPainter, world: World) -> None:
    """Every obstacle's outline and the arena's alone, in the world frame: drawn over a grid
    map, so that what the robot believes can be told from what is there (the map's
    confident cells would otherwise hide the obstacles under them)."""
    painter.setBrush(Qt.BrushStyle.NoBrush)
    painter.setPen(pen(OUTLINE_OVER_MAP, 1.2))
    _draw_obstacles(painter, world)
    painter.drawRect(QRectF(0, 0, world.width, world.height))


def map_qimage(prob: np.ndarray) -> QImage:
    """Occupancy as an image: dark = occupied, light = free, unknown (0.5) transparent.

    Row 0 of the array is the lowest y; drawn into a rectangle whose top edge is the
    lowest y (the view flips y), the rows land the right way up.
    """
    p = np.nan_to_num(np.asarray(prob, dtype=float), nan=0.5).clip(0.0, 1.0)
    ny, nx = p.shape
    rgba = np.empty((ny, nx, 4), dtype=np.uint8)
    occupied = p > 0.5
    shade = np.where(occupied, 30, 255).astype(np.uint8)
    rgba[..., 0] = shade
    rgba[..., 1] = shade
    rgba[..., 2] = np.where(occupied, 30, 250).astype(np.uint8)
    rgba[..., 3] = (np.abs(p - 0.5) * 2 * 235).astype(np.uint8)
    data = np.ascontiguousarray(rgba)
    image = QImage(data.data, nx, ny, nx * 4, QImage.Format.Format_RGBA8888)
    return image.copy()  # own the pixels: the array goes away


def draw_map_image(painter: QPainter, image: QImage, x0: float, y0: float,
                   cell: float) -> None:
    """The grid map, in the start frame (the map's frame)."""
    rect = QRectF(x0, y0, image.width() * cell, image.height() * cell)
    painter.drawImage(rect, image)


def draw_robot(painter: QPainter, pose: Pose, radius: float, colour: QColor, *,
               dashed: bool = False, fill_alpha: int = 40) -> None:
    """A body outline with a heading mark (a line to the front and a notch there)."""
    style = Qt.PenStyle.DashLine if dashed else Qt.PenStyle.SolidLine
    fill = QColor(colour)
    fill.setAlpha(fill_alpha)
    painter.setPen(pen(colour, 2.0, style))
    painter.setBrush(fill)
    centre = QPointF(pose.x, pose.y)
    painter.drawEllipse(centre, radius, radius)
    c, s = math.cos(pose.heading), math.sin(pose.heading)
    tip = QPointF(pose.x + c * radius * 1.35, pose.y + s * radius * 1.35)
    painter.setPen(pen(colour, 2.4))
    painter.drawLine(centre, tip)
    wing = radius * 0.35
    left = QPointF(tip.x() - c * wing - s * wing * 0.7, tip.y() - s * wing + c * wing * 0.7)
    right = QPointF(tip.x() - c * wing + s * wing * 0.7, tip.y() - s * wing - c * wing * 0.7)
    painter.setBrush(colour)
    painter.drawPolygon(QPolygonF([tip, left, right]))


def draw_cones(painter: QPainter, pose: Pose, distances: Sequence[float], body: Body,
               near_mm: float = 30.0) -> None:
    """The eight sensor cones: as long as what each sensor sees (clipped), faint when it
    sees nothing, red when the obstacle is near."""
    c, s = math.cos(pose.heading), math.sin(pose.heading)
    half = math.radians(CONE_HALF_ANGLE_DEG)
    for sensor, distance in zip(body.sensors, distances):
        ox = pose.x + c * sensor.x - s * sensor.y
        oy = pose.y + s * sensor.x + c * sensor.y
        seen = math.isfinite(distance)
        length = min(max(distance, 1.0), CONE_REACH_MM) if seen else CONE_REACH_MM
        direction = pose.heading + sensor.direction
        points = [QPointF(ox, oy)]
        for k in range(9):
            a = direction - half + 2 * half * k / 8
            points.append(QPointF(ox + length * math.cos(a), oy + length * math.sin(a)))
        if seen:
            colour = CONE_NEAR if distance < near_mm else CONE_SEEN
            fill = QColor(colour)
            fill.setAlpha(90)
            painter.setPen(pen(colour, 1.0))
            painter.setBrush(fill)
        else:
            painter.setPen(pen(QColor(120, 120, 120, 70), 0.8, Qt.PenStyle.DotLine))
            painter.setBrush(CONE_NOTHING)
        painter.drawPolygon(QPolygonF(points))


def draw_goal(painter: QPainter, goal: Goal, tolerance: float, *, active: bool,
              min_radius: float) -> None:
    """The goal: a ring (the distance tolerance), a cross and the heading arrow."""
    colour = QColor(GOAL_COLOUR) if active else QColor(150, 110, 110)
    style = Qt.PenStyle.SolidLine if active else Qt.PenStyle.DashLine
    painter.setPen(pen(colour, 2.0, style))
    painter.setBrush(QBrush(QColor(colour.red(), colour.green(), colour.blue(), 35)))
    r = max(tolerance, min_radius)
    centre = QPointF(goal.x, goal.y)
    painter.drawEllipse(centre, r, r)
    arm = r * 1.6
    painter.drawLine(QPointF(goal.x - arm, goal.y), QPointF(goal.x + arm, goal.y))
    painter.drawLine(QPointF(goal.x, goal.y - arm), QPointF(goal.x, goal.y + arm))
    if goal.heading is not None:
        draw_arrow(painter, goal.x, goal.y, goal.heading, max(40.0, 3 * r),
                   colour)


def draw_arrow(painter: QPainter, x: float, y: float, heading: float, length: float,
               colour: QColor) -> None:
    c, s = math.cos(heading), math.sin(heading)
    tip = QPointF(x + c * length, y + s * length)
    painter.setPen(pen(colour, 2.4))
    painter.drawLine(QPointF(x, y), tip)
    head = length * 0.28
    path = QPainterPath(tip)
    path.lineTo(tip.x() - c * head - s * head * 0.5, tip.y() - s * head + c * head * 0.5)
    path.lineTo(tip.x() - c * head + s * head * 0.5, tip.y() - s * head - c * head * 0.5)
    path.closeSubpath()
    painter.setBrush(colour)
    painter.drawPath(path)


def draw_start(painter: QPainter) -> None:
    """The start pose, the origin of the start frame: a small grey arrow along x."""
    grey = QColor(110, 110, 110)
    painter.setPen(pen(grey, 1.0, Qt.PenStyle.DotLine))
    painter.setBrush(Qt.BrushStyle.NoBrush)
    painter.drawEllipse(QPointF(0, 0), 6.0, 6.0)
    draw_arrow(painter, 0.0, 0.0, 0.0, 30.0, grey)


SECTOR_FILLS = {  # the exploration's sector states; unmarked sectors are left clear
    "free": QColor(70, 180, 90, 70),
    "obstacle": QColor(235, 120, 30, 95),
    "unreachable": QColor(80, 80, 80, 95),
}
SECTOR_GRID = QColor(60, 60, 150, 110)
SECTOR_TARGET = QColor(30, 90, 220)
SECTOR_TEMPORARY = QColor(230, 200, 0)


def draw_sectors(painter: QPainter, picture, target: tuple[int, int] | None) -> None:
    """The exploration's virtual sectors in the start frame: a fill per state, the grid,
    temporary marks outlined yellow and the sector being headed for outlined blue."""
    size = picture.size
    painter.setBrush(Qt.BrushStyle.NoBrush)
    for j, row in enumerate(picture.states):
        for i, state in enumerate(row):
            fill = SECTOR_FILLS.get(state.value)
            if fill is not None:
                painter.fillRect(QRectF(picture.x0 + i * size, picture.y0 + j * size,
                                        size, size), fill)
    painter.setPen(pen(SECTOR_GRID, 1.0, Qt.PenStyle.DotLine))
    width, height = picture.columns * size, picture.rows * size
    for i in range(picture.columns + 1):
        x = picture.x0 + i * size
        painter.drawLine(QPointF(x, picture.y0), QPointF(x, picture.y0 + height))
    for j in range(picture.rows + 1):
        y = picture.y0 + j * size
        painter.drawLine(QPointF(picture.x0, y), QPointF(picture.x0 + width, y))
    marks = [(SECTOR_TEMPORARY, s) for s in sorted(picture.temporary)]
    if target is not None:
        marks.append((SECTOR_TARGET, target))
    for colour, (i, j) in marks:
        painter.setPen(pen(colour, 2.5))
        painter.drawRect(QRectF(picture.x0 + i * size, picture.y0 + j * size, size, size))
