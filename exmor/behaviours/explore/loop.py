"""Knowing when a wall-following run has gone once round: back at its start.

The paper's steps 2 and 8 follow a wall "till start position is reached". The tracker
watches the odometry pose: it counts the path length and the signed turning (the heading
change summed tick by tick, so a full turn is 360 degrees, not 0), notes when the robot has
left the start, and calls the loop closed when it comes back within `close_radius` of the
start after turning at least `close_turn_deg` (225 degrees: a loop is back at its start
about three quarters round, before its last corner, while a U-turn past the start, as a
follower of the other side makes, turns only half a turn). Which way it went round says
what was followed: with the wall on the robot's left, going round an obstacle runs
counter-clockwise (+360 degrees) and going round the inside of the outer wall clockwise
(-360); a closed loop tells by the sign of the area its ring encloses, any other by the
sign of its turning (`kind`).

Odometry drifts: the robot may pass its start too far away to recognise it, which is the
paper's known weakness ("the robot sometimes surrounds already visited obstacles or the
outer wall"). The tracker then closes the loop when the robot comes back onto the first
`rejoin_length` mm of its own path, going the same way (within `rejoin_radius` of it, and
within 60 degrees of the heading its nearest point was driven at) with the wall in sight,
after turning at least `close_turn_deg` (`rejoined`);
failing that it closes the loop anyway once the turning reaches `overshoot_deg` (two
turns), marking it `overshot`: not one and a half, for a wall that juts out of the outer
wall turns the loop half a turn more before it is back (along the jut, round its tip, back
along its other side). It gives up when the path gets longer than `max_length`
(`abandoned`): either way the run goes on and never loops forever. A follower that lost its
wall (nothing on the left for `lost_after` mm: it went astray or curves about in free
space) ends the loop as `lost`, which is not a loop round anything. Turning left meanwhile,
as round a thin black wall's tip the sensors miss (the e-puck in room 800051: 323 mm and
242°, lap after lap lost at 300 mm), it is lost only at `lost_turn_deg` or twice the
distance (`_rounding_a_tip`). A loop that has had a wall in sight for `untwisted_length`
mm and loses it within `rejoin_radius` of its start is closed there: a lap that lost a
wall the sensors barely see (a black wall's tip) just before it was back (the e-puck in
room 63017 lost four laps so, 51-63 mm from their starts, and the exploration gave up
with the map complete).

A lap can also be twisted, turning a whole turn each way: following the outer wall, the
robot leaves it at an obstacle close beside it, goes round that (+360°) and back onto the
wall (room 4730 with noise: -5° a lap). So once the path is longer than
`untwisted_length`, coming back to the start or its first stretch going its way closes the
loop whatever the turning: no U-turn past the start goes its way, and the only way back
onto its own path going its way is round a loop. Without that the robot went round that
room eight times, 117 mm off its start each time, until `max_length` gave up on the whole
exploration (coverage 0.955 by then).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

OBSTACLE, OUTER_WALL = "obstacle", "outer wall"

RING_AREA_SHARE = 0.01
"""A ring that encloses less than this share of its length squared tells nothing by the
sign of its area (a room's lap encloses about 0.05 of it, a square 1/16, a circle 1/4π)."""

ROUNDING_MIN_DEG = 90.0
"""Turned left at least this much with no wall in sight, a follower is rounding a wall's tip
(the e-puck, round a thin black wall's: 224° after 300 mm unseen, 242° in all), and the
wall is lost only at `LoopTracker.lost_turn_deg` or twice `lost_after`."""

REJOIN_SHARE = 0.04
"""A lap the outer wall's way round (clockwise) comes back onto its first stretch within
this share of the path so far (the odometry's drift grows with it), at least
`close_radius` and at most `rejoin_radius`: a lap of a small room is not 80 mm off its
first stretch by drift, but beside it, across the room (room 210010, 405 x 297 mm: a lap
67 mm from the bottom wall "rejoined" its first stretch 79 mm away and left the corner
behind a thin wall unvisited, coverage 0.89). A room's lap of 2 m or more, and a loop
round an obstacle, keep `rejoin_radius`."""

START_HEADING_DEG = 90.0
"""Coming back within `close_radius` of the start closes a loop only going within this of
a heading the loop had there: a start at the mouth of a pocket behind a thin wall is passed
going the other way on the near side of the wall, before the pocket has been gone round."""


@dataclass
class LoopTracker:
    """Follows one loop of wall following, tick by tick (`update`)."""

    start: tuple[float, float, float]  # x, y mm and heading rad where the loop began
    close_radius: float = 40.0  # mm: this near the start again closes the loop
    leave_radius: float = 80.0  # mm: first the robot must have been this far away
    max_length: float = 20_000.0  # mm: longer than this, the loop is abandoned
    overshoot_deg: float = 720.0  # turned this much without closing: closed, overshot
    rejoin_radius: float = 80.0  # mm: this near the loop's first stretch closes it too
    rejoin_length: float = 300.0  # mm: how much of the path's start counts as its first stretch
    close_turn_deg: float = 225.0  # a loop closes only after turning at least this much
    lost_after: float = 300.0  # mm without a wall on the left: the wall is lost, unless
    lost_turn_deg: float = 300.0  # it rounds a tip (`_rounding_a_tip`): lost at this turn
    untwisted_length: float = 1500.0  # mm: after this, back at the start closes whatever
    # the turning (a twisted lap, see the module's docstring)
    points: list[tuple[float, float]] = field(default_factory=list)
    length: float = 0.0  # mm travelled since the start
    turning: float = 0.0  # rad, signed, counter-clockwise positive
    left_start: bool = False
    closed: bool = False
    overshot: bool = False
    rejoined: bool = False  # closed on its first stretch, not at its very start
    abandoned: bool = False
    lost: bool = False  # the wall was out of sight too long: not a loop round anything
    contact_length: float = 0.0  # mm travelled with the wall in sight on the left

    def __post_init__(self) -> None:
        x, y, _ = self.start
        self.points = [(x, y)]
        self._last = self.start
        self._unseen = 0.0
        self._unseen_turning = 0.0  # rad turned since the wall was last in sight
        self._first: list[tuple[float, float, float]] = []  # the first stretch: x, y, heading
        self._first_xy = np.zeros((0, 2))  # the same points as an array, made when asked
        self._joined_at = (x, y)  # where a closed loop came back to

    def update(self, x: float, y: float, heading: float, wall_seen: bool = True) -> bool:
        """One tick's pose, and whether the wall is in sight on the left; True once the
        loop has ended (closed, abandoned or lost)."""
        if self.done:
            return True
        lx, ly, lh = self._last
        step = math.hypot(x - lx, y - ly)
        self.length += step
        turn = math.remainder(heading - lh, math.tau)
        if wall_seen:
            self.contact_length += step
            self._unseen = self._unseen_turning = 0.0
        else:
            self._unseen += step
            self._unseen_turning += turn
        self.turning += turn
        self._last = (x, y, heading)
        if (x, y) != self.points[-1]:
            self.points.append((x, y))
            if self.length <= self.rejoin_length:
                self._first.append((x, y, heading))
        away = math.hypot(x - self.start[0], y - self.start[1])
        if away >= self.leave_radius:
            self.left_start = True
        turned_enough = abs(self.turning) >= math.radians(self.close_turn_deg) \
            or self.length > self.untwisted_length
        if self.left_start and away <= self.close_radius and turned_enough \
                and self._unseen <= self.lost_after and self._going_its_way(x, y, heading):
            self.closed = True  # (never while the wall is out of sight: round nothing)
        elif turned_enough and wall_seen and self.length > 2 * self.rejoin_length \
                and self._on_first_stretch(x, y, heading):
            self.closed = self.rejoined = True
        elif abs(self.turning) >= math.radians(self.overshoot_deg):
            self.closed = self.overshot = True
        elif self.length > self.max_length:
            self.abandoned = True
        elif self._unseen > self.lost_after and self.contact_length >= self.untwisted_length \
                and away <= self.rejoin_radius:
            self.closed = True  # a lap lost just before its start: closed there
        elif self._unseen > self.lost_after and not (
                self._rounding_a_tip() and self._unseen <= 2 * self.lost_after):
            self.lost = True
        return self.done

    def _rounding_a_tip(self) -> bool:
        """Whether the robot, out of sight of any wall, turns left the way a left-hand
        follower rounds a thin wall's tip: at least `ROUNDING_MIN_DEG`, less than
        `lost_turn_deg` (more is a circle in free space). Straight on, or turning right, it
        went astray."""
        turned = self._unseen_turning
        return math.radians(ROUNDING_MIN_DEG) <= turned < math.radians(self.lost_turn_deg)

    def _going_its_way(self, x: float, y: float, heading: float) -> bool:
        """Back at the start going the way the loop left it (within `START_HEADING_DEG` of a
        heading it had on its first stretch near here). Past the tip of a wall jutting out
        beside the start, the robot comes by its start going the other way, before it has
        gone round the far side of the jut: that is not the loop's end."""
        r2 = (2 * self.close_radius) ** 2
        sx, sy, sh = self.start
        near = [(sx, sy, sh), *((px, py, ph) for px, py, ph in self._first
                                if (x - px) ** 2 + (y - py) ** 2 <= r2)]
        return any(abs(math.remainder(heading - ph, math.tau)) <= math.radians(START_HEADING_DEG)
                   for _, _, ph in near)

    def _on_first_stretch(self, x: float, y: float, heading: float) -> bool:
        """Back on the path's first stretch, going its way (not along a wall's other side).

        The way is that of the stretch's nearest point: a point farther off whose heading
        fits may lie across a thin wall (the Khepera I in room 900045 with noise, coming
        down a passage beside the wall whose tip the lap had rounded: 80 mm from a point
        driven its way, 50 mm from the nearest, driven at 91° to it, and "rejoined" at
        -20° of turning, its ring leaving a third of the room out). Asked every tick of a
        long loop, of hundreds of points: their distances are one numpy pass."""
        first = self._first
        if not first:
            return False
        if len(self._first_xy) != len(first):  # the stretch is complete by then; once
            self._first_xy = np.array([(px, py) for px, py, _ in first]).reshape(-1, 2)
        offset = self._first_xy - (x, y)
        offset *= offset
        radius = self.rejoin_radius if self.turning > 0 else min(
            self.rejoin_radius, max(self.close_radius, REJOIN_SHARE * self.length))
        squared = offset[:, 0] + offset[:, 1]
        nearest = int(np.argmin(squared))
        if squared[nearest] > radius ** 2:
            return False
        px, py, ph = first[nearest]
        if abs(math.remainder(heading - ph, math.tau)) > math.radians(60):
            return False  # beside it across a thin wall or a passage, going another way
        self._joined_at = (px, py)
        return True

    def ring(self) -> list[tuple[float, float]]:
        """The path, closed back to where it rejoined itself (its start, or the point of its
        first stretch it came back to) when it closed there, so that its sectors make a ring
        with no gap; as travelled when it did not close (overshot, lost, abandoned)."""
        if not self.closed or self.overshot:
            return list(self.points)
        return [*self.points, self._joined_at]

    @property
    def done(self) -> bool:
        return self.closed or self.abandoned or self.lost

    @property
    def kind(self) -> str:
        """What the loop went round: an obstacle (counter-clockwise, the wall on the robot's
        left) or the outer wall (clockwise).

        A loop that closed after turning at least `close_turn_deg` either way went round
        something, and the sign of the area its ring encloses says which way: the follower
        may have circled in free space on the way (where it lost a thin wall's tip), and
        each such circle adds a whole turn to the turning but only its own small area (room
        63049 with noise: laps of the room turned +400°, were taken for obstacles met first
        one after another, and the exploration ran to its time limit). Any other loop (not
        closed, overshot, a twisted lap closed by its length, or one whose ring is too thin
        to tell, see `_ring_area`) has only its turning.
        """
        area = self._ring_area()
        if area is not None:
            return OBSTACLE if area > 0 else OUTER_WALL
        return OBSTACLE if self.turning > 0 else OUTER_WALL

    def _ring_area(self) -> float | None:
        """The signed area of the ring when it tells the way round: the loop closed after
        turning at least `close_turn_deg`, and the ring encloses at least `RING_AREA_SHARE`
        of its length squared. A lap of a labyrinth runs along both sides of every wall
        and encloses next to nothing (240 mm² for a 3.1 m lap), and its sign is noise."""
        if not self.closed or self.overshot \
                or abs(self.turning) < math.radians(self.close_turn_deg):
            return None
        return telling_area(self.ring())

    @property
    def round_its_inside(self) -> bool:
        """Whether the loop surely went round an obstacle: it closed round a counter-clockwise
        ring (`kind` told by the ring). Going round the room runs clockwise, so such a loop
        is never the outer wall, however long."""
        area = self._ring_area()
        return area is not None and area > 0

    def summary(self) -> dict[str, object]:
        return {"kind": self.kind, "length_mm": round(self.length, 1),
                "turning_deg": round(math.degrees(self.turning), 1),
                "closed": self.closed, "overshot": self.overshot, "rejoined": self.rejoined,
                "abandoned": self.abandoned, "lost": self.lost,
                "contact_mm": round(self.contact_length, 1)}


def signed_area(points: list[tuple[float, float]]) -> float:
    """mm², positive when the closed polyline `points` runs counter-clockwise (the shoelace
    formula): each part of the plane counts as often as the path winds round it, so a small
    circle the follower drove in free space adds only its own small area."""
    if len(points) < 3:
        return 0.0
    xy = np.asarray(points, dtype=float)
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def telling_area(points: list[tuple[float, float]]) -> float | None:
    """`signed_area` of the closed polyline `points` when it is at least `RING_AREA_SHARE`
    of its length squared, so that its sign tells the way round; else None."""
    area = signed_area(points)
    return area if abs(area) >= RING_AREA_SHARE * path_length(points) ** 2 else None


def runs_clockwise(points: list[tuple[float, float]]) -> bool:
    """Whether the closed polyline `points` runs clockwise, as a lap of the room does with
    the wall on the left, enclosing at least `RING_AREA_SHARE` of its length squared."""
    area = telling_area(points)
    return area is not None and area < 0


def encloses(points: list[tuple[float, float]], x: float, y: float) -> bool:
    """Whether the closed polyline `points` goes round the point (x, y) (even-odd rule):
    a loop that closed without enclosing the obstacle it set out to circle went round
    nothing."""
    inside = False
    n = len(points)
    for k in range(n):
        (ax, ay), (bx, by) = points[k], points[(k + 1) % n]
        if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
            inside = not inside
    return inside


def same_path(points: list[tuple[float, float]], other: list[tuple[float, float]],
              within: float, share: float) -> bool:
    """Whether two paths run along each other: at least `share` of each one's points lie
    within `within` mm of a point of the other. Unlike a middle inside a loop, it holds for
    a loop that pinches in round an obstacle, whose middle lies outside it."""
    a, b = np.asarray(points, dtype=float), np.asarray(other, dtype=float)
    if not len(a) or not len(b):
        return False
    near = np.hypot(a[:, None, 0] - b[None, :, 0], a[:, None, 1] - b[None, :, 1]) <= within
    return bool(near.any(axis=1).mean() >= share and near.any(axis=0).mean() >= share)


def middle(points: list[tuple[float, float]]) -> tuple[float, float]:
    """The mean of a loop's points: where the robot turns away from, and what tells one
    obstacle's loops from another's."""
    return (sum(p[0] for p in points) / len(points), sum(p[1] for p in points) / len(points))


def path_length(points: list[tuple[float, float]]) -> float:
    """mm along the polyline `points`, as driven."""
    return sum(math.dist(a, b) for a, b in zip(points, points[1:]))


def inside_by(points: list[tuple[float, float]], x: float, y: float, margin: float) -> bool:
    """Whether (x, y) lies inside the closed polyline `points` and more than `margin` mm from
    every one of its segments: seen there, a thing is not the wall the loop followed."""
    if not encloses(points, x, y):
        return False
    n = len(points)
    for k in range(n):
        (ax, ay), (bx, by) = points[k], points[(k + 1) % n]
        dx, dy = bx - ax, by - ay
        length2 = dx * dx + dy * dy
        t = 0.0 if length2 == 0 else min(max(((x - ax) * dx + (y - ay) * dy) / length2, 0.0), 1.0)
        if math.hypot(x - ax - t * dx, y - ay - t * dy) <= margin:
            return False
    return True
