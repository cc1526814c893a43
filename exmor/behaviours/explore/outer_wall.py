"""Steps 1-6 of the exploration: seek a wall, follow the outer wall once round, build the
sector array over it (`OuterWall`, a part of `ExploreLevel`).

An obstacle met first and gone round is remembered (`_early_loops`) and turned away from;
the outer wall is the first loop its way round (clockwise) that is long enough, or the
longest after `MAX_EARLY_LOOPS` loops.
"""

from __future__ import annotations

import math

from exmor.behaviours.command import STOP, MotionCommand
from exmor.behaviours.explore.following import WALL_SEEN_MM
from exmor.behaviours.explore.labels import labelled
from exmor.behaviours.explore.loop import (OBSTACLE, LoopTracker, encloses, middle, path_length,
                                           runs_clockwise, same_path)
from exmor.behaviours.explore.picture import Phase
from exmor.behaviours.explore.sectors import SectorGrid, SectorState
from exmor.behaviours.levels import Proposal
from exmor.behaviours.percept import Percept

ESCAPE_TURN_S = 4.0
"""Turning away from an obstacle met first (until the robot faces away from the middle of
its loop) lasts at most this long: between two walls something is always near, and turning
until nothing is would turn on the spot for ever."""

ALIGN_TURN_S = 4.0
"""Before following a wall, the robot turns right until its front is clear and the wall is
not on its right only (at most this long: two thirds of a turn), so the wall is on its
left when following starts: met head on or on the right, the left-hand follower (or the
avoid level) would turn it left, the wall would end up on its right and the follower curve
about in free space looking for a wall on its left. Turning right takes a wall on the right
past the front sensors to the left, in sight all the way. With nothing near on the left,
the front is clear only when it sees no wall at all (`wall_on_left`)."""

WALL_CONTACT_SHARE = 0.5
"""A loop along a wall (the outer wall, or an obstacle met first) has it in sight for most
of its length; one that had it for less than this share curved about in free space and
closed on itself by chance: it went round nothing, is no obstacle met first and no outer
wall, and does not count towards `MAX_EARLY_LOOPS`."""

MIN_OUTER_LOOP_MM = 600.0
"""A loop the outer wall's way round (clockwise) shorter than this went round a pocket
between walls, not a room a Khepera explores (its path along the walls would enclose less
than about 250 x 50 mm): it is no outer wall, and seeking goes on."""

SAME_LOOP_MM = 40.0
SAME_LOOP_SHARE = 0.8
"""A loop too short for a room runs along one found before when this share of each one's
points lies within this distance of the other's: the same walls, followed again."""

MAX_EARLY_LOOPS = 4
"""Loops gone round the obstacle's way before any went round the outer wall's: at this
many, the longest is taken for the outer wall. With odometry drift and walls jutting out of
it, a lap of the outer wall can add up to a counter-clockwise turn; going round it again
and again would never end. A loop round an obstacle gone round before
(`gone_round_before`) does not count, but at twice this many loops in all the longest is
taken as well."""

ROOM_SPAN = 0.75
"""An obstacle met first whose loop spans this share of the room's sector array both
ways is no obstacle (`spans_room`)."""

LOST_IN_A_ROW = 3
SAME_PLACE_MM = 100.0
"""Loops in a row that went round nothing (the follower lost its wall, or curved about in
free space), each begun within SAME_PLACE_MM of where the one before began, mean the robot
meets the same wall at the same place and loses it the same way each time: it turns away
and seeks another wall, each time in another direction ..."""

LOST_ANYWHERE = 6
"""... as do this many in a row wherever they began (a lap lost at one place, a circle in
free space at another, and again) ..."""

SEEK_ELSEWHERE_TRIES = 4
"""... at most this often; then the exploration ends, saying why."""

SEEK_ELSEWHERE_TURN_DEG = 72.0
"""Each new try turns this much farther than the last (180°, 252°, 324°, ...)."""

SEEK_ELSEWHERE_PLAN = "turn away and seek another wall"
NO_ROOM_PLAN = "each went round an obstacle: turn away and seek another wall"

SEEK_LIMIT_S = 45.0
"""Seeking straight ahead longer than this finds no wall in any room of a few metres: the
robot is pushing against something it cannot see, and the odometry runs on."""


class OuterWall:
    """The seek and outer-wall phases of `ExploreLevel`; their state is the level's (set in
    its `__init__`)."""

    def _seek(self, percept: Percept) -> Proposal:
        d = percept.distances
        if self._escaping:  # an obstacle was met first: turn away from it, then go straight
            off = math.remainder(self._escape_heading - percept.pose.heading, math.tau)
            if abs(off) > math.radians(15) and percept.time - self._escape_since < ESCAPE_TURN_S:
                return Proposal(MotionCommand(0.0, -60.0 if off > 0 else 60.0),
                                fired="explore: turn away")
            self._escaping = False
            self._seek_since = percept.time
        if percept.time - self._seek_since > SEEK_LIMIT_S:
            self.watch.why = f"sought a wall straight ahead for {SEEK_LIMIT_S:g} s"
            return self._recover(percept)
        ahead = min(d[2], d[3])
        if ahead < self.settings.seek or (not self._early_loops and
                                          min(d[0], d[1]) < self.settings.seek):
            if self._early_obstacle_ahead(percept, ahead):
                self._escape(percept)  # the obstacle already gone round: not again
                return Proposal(MotionCommand(0.0, 60.0), fired="explore: known obstacle")
            self.phase = Phase.OUTER
            self.follower.max_length = 20_000.0
            self.follower.tracker = None
            self._align_since = percept.time
            return self._outer(percept)
        return Proposal(MotionCommand(self.forward_speed, 0.0), fired="explore: seek a wall")

    def _outer(self, percept: Percept) -> Proposal:
        if self._align_since is not None:  # first the wall onto the left
            if not wall_on_left(percept.distances, self.settings.seek) \
                    and percept.time - self._align_since < ALIGN_TURN_S:
                return Proposal(MotionCommand(0.0, 60.0), fired="explore: wall on the left")
            self._align_since = None
        proposal = self.follower.propose(percept)
        tracker = self.follower.tracker
        assert tracker is not None
        if not tracker.done:
            return labelled(proposal, "outer wall")
        if tracker.abandoned:
            return self._finish(percept, False, f"the loop along the outer wall did not close "
                                f"within {tracker.max_length / 1000:g} m")
        short = (not tracker.lost and tracker.kind != OBSTACLE
                 and tracker.length < MIN_OUTER_LOOP_MM
                 and tracker.contact_length >= WALL_CONTACT_SHARE * tracker.length)
        faint = not tracker.lost and tracker.contact_length < WALL_CONTACT_SHARE * tracker.length
        if tracker.lost or (faint and not self._faint_loop_again(percept, tracker)) or (
                short and not self._short_loop_again(percept, tracker)):
            # it curved off into free space: no loop round anything, seek on
            self.loops.append(tracker.summary())
            self.phase = Phase.SEEK
            start, before = tracker.start, self._lost_at
            again = before is not None and math.dist(start, before) <= SAME_PLACE_MM
            self._lost_in_a_row = self._lost_in_a_row + 1 if again else 1
            self._lost_at = start
            self._lost_since_kept += 1
            if self._lost_in_a_row >= LOST_IN_A_ROW or self._lost_since_kept >= LOST_ANYWHERE:
                return self._seek_elsewhere(percept, short)
            return Proposal(STOP, fired="explore: wall lost")
        self._lost_in_a_row, self._lost_at, self._lost_since_kept = 0, None, 0
        again = tracker.kind == OBSTACLE and gone_round_before(tracker.ring(), self._early_loops)
        if again:
            self._early_again += 1
            self.revisits += 1
        loops_so_far = len(self._early_trackers) + 1
        if tracker.kind == OBSTACLE and loops_so_far - self._early_again < MAX_EARLY_LOOPS \
                and loops_so_far < 2 * MAX_EARLY_LOOPS:
            # an inner obstacle was the first wall met (or one met before, met again)
            self._early_loops.append(tracker.ring())
            self._early_trackers.append(tracker)
            self.loops.append(tracker.summary())
            self._escape(percept, tracker.points)
            self.phase = Phase.SEEK
            return Proposal(STOP, fired="explore: that was an obstacle")
        if tracker.kind == OBSTACLE:  # loop after loop, and none the outer wall's way round
            loops = [*self._early_trackers, tracker]
            # a loop that closed round a counter-clockwise ring went round an obstacle,
            # however long (the e-puck in room 25014, ideal, went nine times round a polygon
            # beside the wall, and the longest loop, 603 mm, was taken for the room:
            # complete at coverage 0.43); one the turning alone told may be the room
            rooms = [t for t in loops if not t.round_its_inside]
            if not rooms:  # every one went round an obstacle: the room is still to be found
                return self._no_room_yet(percept, tracker, len(loops))
            if tracker is not max(rooms, key=lambda t: t.length):
                self.loops.append(tracker.summary())  # the earlier ones are listed already
            tracker = max(rooms, key=lambda t: t.length)
            self.recoveries.append({
                "time": round(percept.time, 1), "phase": Phase.SEEK.value,
                "why": f"went round {len(loops)} obstacles and found no outer wall",
                "plan": "the longest loop is taken for the outer wall"})
            self._early_loops = [t.ring() for t in loops if t is not tracker]
        self._build_grid(tracker, percept.time)
        self.phase = Phase.NAVIGATE
        return Proposal(STOP, fired="explore: outer wall done")

    def _short_loop_again(self, percept: Percept, tracker: LoopTracker) -> bool:
        """Whether a loop too short for a room (`MIN_OUTER_LOOP_MM`) went round one found
        before seeking in another direction: every way out led back along the same walls,
        so they are the room's (rooms 210018 and 210024, about 330 x 255 and 300 x 280 mm,
        ended "no wall could be followed round" with their maps complete). Else it is
        remembered, with the try it was found in."""
        ring = tracker.ring()
        tries = self._tries(SEEK_ELSEWHERE_PLAN)
        if any(earlier < tries and same_path(ring, loop, SAME_LOOP_MM, SAME_LOOP_SHARE)
               for earlier, loop in self._short_loops):
            self.recoveries.append({
                "time": round(percept.time, 1), "phase": Phase.OUTER.value,
                "why": f"a loop of {tracker.length:.0f} mm along the walls was found again "
                       "from another direction",
                "plan": "it is taken for the outer wall of a small room"})
            return True
        self._short_loops.append((tries, ring))
        return False

    def _faint_loop_again(self, percept: Percept, tracker: LoopTracker) -> bool:
        """Whether a loop closed round a counter-clockwise ring with its wall in sight for
        less than `WALL_CONTACT_SHARE` of it runs along such a loop found before: curving
        about in free space does not come round the same way twice, so it went round
        something the sensors barely see (the e-puck in room 1200041 with noise, round a
        thin black pillar, in sight for 35 mm of each 740 mm loop: twelve loops "round
        nothing", 250 s). It is taken for an obstacle met first; else it is remembered."""
        if not tracker.round_its_inside:
            return False
        ring = tracker.ring()
        if any(same_path(ring, loop, SAME_LOOP_MM, SAME_LOOP_SHARE) for loop in self._faint_loops):
            self.recoveries.append({
                "time": round(percept.time, 1), "phase": Phase.OUTER.value,
                "why": f"a loop of {tracker.length:.0f} mm with a wall in sight for "
                       f"{tracker.contact_length:.0f} mm was gone round again",
                "plan": "it is taken for an obstacle the sensors barely see"})
            return True
        self._faint_loops.append(ring)
        return False

    def _no_room_yet(self, percept: Percept, tracker: LoopTracker, loops: int) -> Proposal:
        """Loop after loop round an obstacle (each closed round a counter-clockwise ring):
        seek another wall."""
        self.loops.append(tracker.summary())
        self._early_loops.append(tracker.ring())
        self._early_trackers.append(tracker)
        return self._seek_another_wall(percept, f"went round {loops} obstacles and found no "
                                       "outer wall", NO_ROOM_PLAN, "",
                                       "explore: that was an obstacle", tracker.points)

    def _build_grid(self, tracker: LoopTracker, now: float) -> None:
        """Steps 3-6, and the obstacles met before the outer wall."""
        points = tracker.ring()
        grid = SectorGrid.covering(points, self.settings.sector)
        loop = grid.sectors_on_path(points)
        grid.mark(loop, SectorState.OBSTACLE)
        self._outer_ring, self._ring_sectors = points, set(loop)
        grid.mark_outside_unreachable()
        for early in self._early_loops:
            sectors = grid.sectors_on_path(early)
            if not sectors:
                continue
            if spans_room(grid, sectors) and path_length(early) >= tracker.length:
                why = "a loop taken for an obstacle met first spans the room"
            elif runs_clockwise(early):
                # its turning said obstacle, its ring the room's way round (room 96019,
                # ideal: laps of the room lost a black wall's tip and circled in free space
                # there; the other laps' insides, the whole room, became unreachable)
                why = "a loop taken for an obstacle met first runs the room's way round"
            else:
                grid.enclose_obstacle(sectors)
                continue
            self.recoveries.append({
                "time": round(now, 1), "phase": Phase.SEEK.value, "why": why,
                "plan": "it went along the outer wall: nothing inside it is given up"})
        self.grid = grid
        self.inside = grid.columns * grid.rows - grid.counts()["unreachable"]
        self.loops.append(dict(tracker.summary(), sectors=len(set(loop))))
        if tracker.overshot:
            self.revisits += 1
        # a loop round an obstacle is never longer than twice the outer wall's
        self.follower.max_length = 2 * tracker.length + 500.0

    def _seek_elsewhere(self, percept: Percept, short: bool) -> Proposal:
        """Loops round nothing, `LOST_IN_A_ROW` at one place or `LOST_ANYWHERE` wherever:
        seek another wall. `short`: the last closed, but too short for a room."""
        lost = (f"went round a loop shorter than {MIN_OUTER_LOOP_MM:g} mm" if short
                else "lost the wall it followed")
        why = (f"{lost} {self._lost_in_a_row} times in a row at one place"
               if self._lost_in_a_row >= LOST_IN_A_ROW else
               f"lost the walls it followed {self._lost_since_kept} times in a row")
        self._lost_in_a_row = self._lost_since_kept = 0
        return self._seek_another_wall(percept, why, SEEK_ELSEWHERE_PLAN,
                                       "no wall could be followed round: ",
                                       "explore: wall lost again, seek another")

    def _seek_another_wall(self, percept: Percept, why: str, plan: str, ending: str,
                           fired: str, loop: list[tuple[float, float]] | None = None
                           ) -> Proposal:
        """Turn away (from `loop`'s middle, else from what is ahead) and seek another wall,
        each time in another direction, at most `SEEK_ELSEWHERE_TRIES` times for one
        `plan`; then end the exploration saying why."""
        tries = self._tries(plan)
        if tries >= SEEK_ELSEWHERE_TRIES:
            self.recoveries.append({"time": round(percept.time, 1), "phase": Phase.OUTER.value,
                                    "why": why, "plan": "give up"})
            return self._finish(percept, False,
                                f"{ending}{why}, after seeking {tries} other walls")
        self.recoveries.append({"time": round(percept.time, 1), "phase": Phase.OUTER.value,
                                "why": why, "plan": plan})
        self._escape(percept, loop)
        self._escape_heading += math.radians(SEEK_ELSEWHERE_TURN_DEG * tries)
        self.phase = Phase.SEEK
        return Proposal(STOP, fired=fired)

    def _tries(self, plan: str) -> int:
        """How often the exploration has recovered with `plan` so far."""
        return sum(1 for r in self.recoveries if r.get("plan") == plan)

    def _escape(self, percept: Percept, loop: list[tuple[float, float]] | None = None) -> None:
        """Turn away from the obstacle gone round (`loop`; else the one ahead), then seek."""
        pose = percept.pose
        self._escaping = True
        self._escape_since = percept.time
        if loop:
            cx, cy = middle(loop)
            self._escape_heading = math.atan2(pose.y - cy, pose.x - cx)
        else:
            self._escape_heading = pose.heading + math.pi

    def _early_obstacle_ahead(self, percept: Percept, ahead: float) -> bool:
        """Whether the wall ahead is an obstacle already gone round (inside its loop)."""
        if not self._early_loops or not math.isfinite(ahead):
            return False
        pose = percept.pose
        reach = self.body.radius + ahead
        px = pose.x + reach * math.cos(pose.heading)
        py = pose.y + reach * math.sin(pose.heading)
        return any(encloses(loop, px, py) for loop in self._early_loops)


def gone_round_before(ring: list[tuple[float, float]],
                      earlier: list[list[tuple[float, float]]]) -> bool:
    """Whether a loop went round an obstacle met first again: its middle lies inside an
    earlier loop, or an earlier loop's middle inside it. Met again from a cul-de-sac
    between it, another obstacle and the wall, the same obstacle can be gone round two
    or three times; counted each time, four such loops made the longest of them the
    "outer wall" (room 12053 with noise: a small dark pillar twice, a 614 mm loop taken for
    the room, coverage 0.70)."""
    here = middle(ring)
    return any(encloses(loop, *here) or encloses(ring, *middle(loop)) for loop in earlier)


def spans_room(grid: SectorGrid, loop: list[tuple[int, int]]) -> bool:
    """Whether a loop's sectors reach across `ROOM_SPAN` of the grid both ways. A loop
    taken for an obstacle met first that does so, and is no shorter than the outer wall's
    loop, went along the outer wall: it turned the obstacle's way only because the follower
    circled in free space somewhere on it (room 4719: at the end of a thin wall it circled
    four times, +720° in all, and the whole room inside that loop was given up as the
    obstacle's inside, coverage 0.85). A real obstacle's loop lies inside the outer wall's
    and is shorter, however tight the room."""
    columns = max(i for i, _ in loop) - min(i for i, _ in loop) + 1
    rows = max(j for _, j in loop) - min(j for _, j in loop) + 1
    return columns >= ROOM_SPAN * grid.columns and rows >= ROOM_SPAN * grid.rows


def wall_on_left(distances: tuple[float, ...], near: float) -> bool:
    """Whether a left-hand follower can start here: nothing within `near` mm of the front
    pair, nor in sight ahead while nothing is that near on the left (the follower, finding
    no wall on its left, would curve left along the one ahead), and a wall in sight on the
    left (90° or 45°) unless none is on the right either (then the follower finds one on
    the left by itself)."""
    d = distances
    ahead, left = min(d[2], d[3]), min(d[0], d[1])
    if ahead < near or (left > near and ahead <= WALL_SEEN_MM):
        return False
    return left <= WALL_SEEN_MM or min(d[4], d[5]) > WALL_SEEN_MM

