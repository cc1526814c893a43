"""Steps 8-13 of the exploration: an unknown obstacle seen ahead is approached, followed once
round and its sectors marked (`Circling`, a part of `ExploreLevel`)."""

from __future__ import annotations

import math

from exmor.behaviours.command import STOP, MotionCommand
from exmor.behaviours.explore.labels import labelled
from exmor.behaviours.explore.loop import OBSTACLE, encloses, inside_by, path_length
from exmor.behaviours.explore.picture import Phase
from exmor.behaviours.explore.sectors import SectorState
from exmor.behaviours.levels import Proposal
from exmor.behaviours.percept import Goal, Percept, goal_geometry
from exmor.maps.model import readings_from_percept

APPROACH_S = 5.0
"""Seconds to get near an obstacle before circling it from wherever the robot is."""

APPROACH_GAIN = 2.0
APPROACH_TURN_DEG_S = 90.0
APPROACH_STEER_WITHIN_DEG = 30.0
"""Getting near turns at GAIN °/s per degree the sighting lies off the heading (at most
TURN °/s): driving on while it lies within STEER_WITHIN degrees, on the spot beyond that
while nothing is near, straight on otherwise. Turned on the spot towards a sighting far
to the side with a wall near, the robot turned into what the avoid level turned it away
from, tick after tick (`several_obstacles`, noise seed 0)."""

OUTER_WALL_TURN_DEG = 225.0
"""A circle that has turned this far clockwise is following the outer wall, not an
obstacle: going round an obstacle with it on the left turns counter-clockwise, and getting
the obstacle onto the left turns only about a quarter turn the other way. The circle is cut
short there (a revisit) rather than going a lap and a half round the room."""

ROOM_AGAIN_SHARE = 0.9
"""A circle whose loop runs through the outer wall's sectors for at least this share of its
own, and is at least this share of that wall's loop long, went round the room again, along
its outer wall, whatever its turning says. Room 95056, ideal: a circle from a wall jutting
out of the outer wall went the room's way round (2,144 mm, the outer loop 2,124 mm, all 31
of its sectors the outer loop's), closed by its length after turning +212°, was taken for
an obstacle, and the room's inside was given up as that obstacle's (coverage 0.84)."""

RING_MARGIN_MM = 20.0
"""Seen this far inside the path round the outer wall, a thing is not that wall (the wall
lies outside the path; the margin allows for the odometry's drift since)."""

FRONT_SENSORS = (1, 2, 3, 4)
"""The sensors that spot an unknown obstacle on the way (45° and 10° left and right)."""


class Circling:
    """The circle phase of `ExploreLevel`; its state is the level's (set in its
    `__init__`)."""

    def _round_the_room_again(self, loop: list[tuple[int, int]], length: float) -> bool:
        """Whether a circle's loop (its sectors, its length in mm) went round the room along
        the outer wall (`ROOM_AGAIN_SHARE`)."""
        grid, ring = self.grid, self._outer_ring
        if grid is None or not ring or not loop:
            return False
        sectors = set(loop)
        on_ring = sectors & set(grid.sectors_on_path(ring))
        return len(on_ring) >= ROOM_AGAIN_SHARE * len(sectors) and \
            length >= ROOM_AGAIN_SHARE * path_length(ring)

    def _start_circle(self, percept: Percept, seen: tuple[float, float]) -> Proposal:
        """Step 8: an unknown obstacle seen at `seen`; get near it and go round it."""
        self.phase = Phase.CIRCLE
        self._circle_point = seen
        self._approach_since = percept.time
        self.follower.tracker = None
        return self._circle(percept)

    def _circle(self, percept: Percept) -> Proposal:
        grid = self.grid
        assert grid is not None
        if self.follower.tracker is None:  # first up to the obstacle, then round it
            d = percept.distances  # near ahead, or already alongside on the left
            near = min(d[0], d[1], d[2], d[3], d[4]) < self.settings.approach
            if not near and percept.time - self._approach_since < APPROACH_S:
                return Proposal(self._towards_sighting(percept),
                                fired="circle: approach the obstacle")
            self.follower.begin(percept)
        proposal = self.follower.propose(percept, reacquire=False)
        tracker = self.follower.tracker
        assert tracker is not None
        cut_short = not tracker.done and \
            tracker.turning <= -math.radians(OUTER_WALL_TURN_DEG)
        if not tracker.done and not cut_short:
            return labelled(proposal, "circle")
        loop = grid.sectors_on_path(tracker.ring(), clamp=True)
        summary = dict(tracker.summary(), sectors=len(set(loop)), cut_short=cut_short)
        self.loops.append(summary)
        self.phase = Phase.NAVIGATE
        self._target = None
        px, py = self._circle_point
        round_it = tracker.closed and encloses(tracker.points, px, py)
        summary["encloses"] = round_it
        if tracker.kind == OBSTACLE and not round_it and not tracker.abandoned:
            # it curved about without going round what it saw (or lost it): nothing to
            # mark, but a sector that keeps showing an obstacle nobody can go round is one
            where = grid.sector_of(px, py)
            if where is not None:
                self._failed[where] = self._failed.get(where, 0) + 1
                if self._failed[where] >= 2:
                    grid.set_state(where, SectorState.OBSTACLE)
                    self._ring_sectors.discard(where)  # explained from now on
            return Proposal(STOP, fired="explore: obstacle lost")
        seen_before = set(loop) & self._circled
        room_again = self._round_the_room_again(loop, tracker.length)
        revisit = tracker.kind != OBSTACLE or tracker.overshot or room_again or (
            bool(loop) and len(seen_before) >= self.settings.revisit_share * len(set(loop)))
        if revisit:
            self.revisits += 1
        summary["revisit"] = bool(revisit)
        if tracker.kind == OBSTACLE and not tracker.abandoned and not room_again:
            summary["unreachable"] = len(grid.enclose_obstacle(loop)["unreachable"])
            if round_it and revisit:
                # circled again for what it saw: that is this obstacle, also where the
                # sighting lies in a sector of the outer wall's ring, explained from now on
                # (an e-puck, ideal, circled a triangle near the wall 10 times in 400 s)
                self._ring_sectors -= {*loop, grid.sector_of(px, py)}
        else:  # the outer wall again, or a loop that never closed: its sectors are walls,
            grid.mark(loop, SectorState.OBSTACLE)  # and so is what it set out to circle
            where = grid.sector_of(px, py)
            if where is not None:
                grid.set_state(where, SectorState.OBSTACLE)
            # the outer wall where its first loop did not show it: explained from now on
            self._ring_sectors -= {*loop, where}
        if tracker.kind == OBSTACLE:
            self._circled |= set(loop)
            if round_it and not tracker.abandoned and not room_again:
                self._obstacle_rings.append(tracker.ring())
        return Proposal(STOP, fired="explore: obstacle done")

    def _towards_sighting(self, percept: Percept) -> MotionCommand:
        """Getting near steers at where the obstacle was seen: driven straight on, a corner
        seen 17° to the right was passed at 50 mm, never came within `approach`, and the
        follower began with nothing beside it and circled in free space (the e-puck in
        `one_obstacle`, noise seed 1: three loops of 200 mm round nothing, 137 s, not 50)."""
        px, py = self._circle_point
        alpha = goal_geometry(percept.pose, Goal(px, py)).alpha
        turn = max(-APPROACH_TURN_DEG_S, min(APPROACH_TURN_DEG_S, APPROACH_GAIN * alpha))
        if abs(alpha) <= APPROACH_STEER_WITHIN_DEG:
            return MotionCommand(self.forward_speed, turn)
        if min(percept.distances[:6]) >= self.settings.detect:  # nothing the avoid level
            return MotionCommand(0.0, turn)  # turns from: face the sighting first
        return MotionCommand(self.forward_speed, 0.0)

    def _unknown_obstacle_ahead(self, percept: Percept) -> tuple[float, float] | None:
        """Where a front sensor sees something near that no known obstacle or wall
        explains (None when there is no such thing)."""
        for reading in readings_from_percept(percept, self.body, FRONT_SENSORS):
            if reading.distance <= self.settings.detect:
                seen = reading.end()
                if self._unexplained(*seen):
                    return seen
        return None

    def _unexplained(self, px: float, py: float) -> bool:
        """Whether something seen at (px, py) lies inside the sector array and in no
        sector (nor half a sector beside one) already known as obstacle or unreachable. The
        outer wall's sectors explain only what is seen near or beyond the path round it: in a
        small room every sector lies beside one of them."""
        grid = self.grid
        assert grid is not None
        margin = grid.size / 2
        near = [grid.sector_of(px + dx, py + dy)
                for dx, dy in ((0, 0), (margin, 0), (-margin, 0), (0, margin), (0, -margin))]
        if near[0] is None:
            return False  # beyond the array: the outer wall
        if any(encloses(ring, px, py) for ring in self._obstacle_rings):
            return False  # an obstacle gone round, wherever its sectors lie
        known = [q for q in near if q is not None
                 and grid.state(q) in (SectorState.OBSTACLE, SectorState.UNREACHABLE)]
        if any(q not in self._ring_sectors for q in known):
            return False
        if not known:
            return True
        # only the outer wall's sectors explain it: unless it lies well inside their path
        return bool(self._outer_ring) and inside_by(self._outer_ring, px, py, RING_MARGIN_MM)

