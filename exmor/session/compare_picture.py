"""A small picture of one student's trials: the arena, its obstacles, the goals and every
path the robot took, as an SVG element to put inline in the report.

Plain text, no Qt: the report must open in any browser and be mailed as one file. World
coordinates are millimetres with y up; the picture flips them, so north stays up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from html import escape

from exmor.geometry import Circle, from_frame
from exmor.khepera.twin.world import World

REACHED_COLOUR = "#1b8a3a"
FAILED_COLOUR = "#c62828"
GOAL_COLOUR = "#1f4e9c"
WALL_COLOUR = "#444444"
OBSTACLE_FILL = "#9e9e9e"


@dataclass(frozen=True)
class DrawnTrial:
    """One trial's true path in the start frame (mm) and whether it succeeded."""

    points: tuple[tuple[float, float], ...]
    success: bool


def _fmt(value: float) -> str:
    return f"{value:.1f}".rstrip("0").rstrip(".")


def arena_svg(world: World, trials: list[DrawnTrial],
              goals: list[tuple[float, float]] = (), *, width_px: int = 240,
              title: str = "") -> str:
    """An <svg> element `width_px` wide: walls and obstacles grey, each path green when
    its trial succeeded and red (with a dot where it ended) when not, the goals as blue
    crosses and the start as a black wedge pointing the start heading."""
    w, h = world.width, world.height
    mm_per_px = w / width_px
    stroke = _fmt(1.6 * mm_per_px)
    start = world.start_pose
    sx, sy, _ = start

    def place(x: float, y: float) -> tuple[float, float]:
        wx, wy = from_frame(x, y, start)
        return wx, h - wy  # y down in SVG

    height_px = max(1, round(width_px * h / w))
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width_px}" '
             f'height="{height_px}" viewBox="0 0 {_fmt(w)} {_fmt(h)}" role="img">']
    if title:
        parts.append(f"<title>{escape(title)}</title>")
    parts.append(f'<rect x="0" y="0" width="{_fmt(w)}" height="{_fmt(h)}" fill="#ffffff" '
                 f'stroke="{WALL_COLOUR}" stroke-width="{_fmt(4 * mm_per_px)}"/>')
    for obstacle in world.obstacles:
        shape = obstacle.primitive()
        if isinstance(shape, Circle):
            parts.append(f'<circle cx="{_fmt(shape.x)}" cy="{_fmt(h - shape.y)}" '
                         f'r="{_fmt(shape.r)}" fill="{OBSTACLE_FILL}" '
                         f'stroke="{WALL_COLOUR}" stroke-width="{stroke}"/>')
        else:
            points = " ".join(f"{_fmt(x)},{_fmt(h - y)}" for x, y in shape.points)
            parts.append(f'<polygon points="{points}" fill="{OBSTACLE_FILL}" '
                         f'stroke="{WALL_COLOUR}" stroke-width="{stroke}"/>')
    arm = 3.5 * mm_per_px
    for gx, gy in goals:
        x, y = place(gx, gy)
        parts.append(f'<path d="M{_fmt(x - arm)},{_fmt(y - arm)}L{_fmt(x + arm)},'
                     f'{_fmt(y + arm)}M{_fmt(x - arm)},{_fmt(y + arm)}L{_fmt(x + arm)},'
                     f'{_fmt(y - arm)}" stroke="{GOAL_COLOUR}" stroke-width="{stroke}"/>')
    for trial in sorted(trials, key=lambda t: t.success):  # the failures underneath
        if not trial.points:
            continue
        colour = REACHED_COLOUR if trial.success else FAILED_COLOUR
        points = " ".join("{},{}".format(*map(_fmt, place(x, y))) for x, y in trial.points)
        parts.append(f'<polyline points="{points}" fill="none" stroke="{colour}" '
                     f'stroke-opacity="0.75" stroke-width="{stroke}" '
                     f'stroke-linejoin="round"/>')
        if not trial.success:
            x, y = place(*trial.points[-1])
            parts.append(f'<circle cx="{_fmt(x)}" cy="{_fmt(y)}" r="{_fmt(2.5 * mm_per_px)}" '
                         f'fill="{FAILED_COLOUR}"/>')
    size = 6 * mm_per_px
    c, s = math.cos(start[2]), math.sin(start[2])
    tip = (sx + c * size, h - (sy + s * size))
    left = (sx - c * size / 2 - s * size / 2, h - (sy - s * size / 2 + c * size / 2))
    right = (sx - c * size / 2 + s * size / 2, h - (sy - s * size / 2 - c * size / 2))
    wedge = " ".join(f"{_fmt(x)},{_fmt(y)}" for x, y in (tip, left, right))
    parts.append(f'<polygon points="{wedge}" fill="#000000"/>')
    parts.append("</svg>")
    return "".join(parts)
