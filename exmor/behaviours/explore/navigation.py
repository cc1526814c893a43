"""Step 7 of the exploration: navigate sector by sector to the nearest unmarked one, through
the goal level, marking each sector entered "free" (`Navigation`, a part of `ExploreLevel`).

A target that cannot be reached in time, or towards which the robot makes no progress, is
given up (marked unreachable) and gets one more try when nothing else is left. Once a
straight drive out of wall sectors has failed, the robot goes back the way it came
(`Trail`) instead, to where it can step into a region holding an unmarked sector.
"""

from __future__ import annotations

import math

from exmor.behaviours.command import STOP
from exmor.behaviours.explore.labels import labelled
from exmor.behaviours.explore.sectors import SectorState
from exmor.behaviours.levels import ARRIVED, Proposal
from exmor.behaviours.percept import Goal, Percept
from exmor.maps.model import readings_from_percept

STALL_PROGRESS_MM = 30.0
"""Getting this much nearer the next waypoint counts as progress. A robot wedged against
something its sensors cannot see (a sharp vertex between two IR cones) while the goal level
and the avoid level take turns makes none, though its wheels turn and its odometry runs on:
after `stall_timeout` seconds of that its target is given up, as after `target_timeout`."""

DITHER_S = 5.0
DITHER_SWITCHES = 8
"""Navigating, getting no `STALL_PROGRESS_MM` nearer the waypoint for `DITHER_S` seconds
while the goal level and the avoid level that overrides it took turns this many times in
those seconds is being stuck: the goal level turns it towards the waypoint behind something,
the avoid level curves it away, and at a vertex between two IR cones (which the twin's body,
held by its wheels, does not slide round) the wheels slip and the odometry runs on, some
20 mm/s; after `stall_timeout` (20 s) the frame was off by 300 mm and the rest of the
exploration was drawn in it (room 9105 with noise)."""

DITHER_WHY = (f"the goal and avoid levels took turns {DITHER_SWITCHES} times in {DITHER_S:g} s, "
              f"no nearer the waypoint")


MAX_RETRACE_FAILURES = 2
"""Going back the way it came failed this often (see `RETRACE_PATIENCE_S`): it is not
tried again."""

RETRACE_MIN_REGION = 3
"""A region of passable sectors smaller than this is a corner of a wall's staircase, not a
place to retrace to (as in `SectorGrid.path_through_walls`)."""

RETRACE_REACH_MM = 20.0
RETRACE_LOOKAHEAD = 4
"""A route's point is reached within this distance; any of the next few reached counts."""

RETRACE_PATIENCE_S = 8.0
"""A way back that reaches no point of its route (30 mm apart) in this many seconds has
failed: the goal and avoid levels take turns at a wall, or the odometry drifted off the
old path. Waiting the navigation's whole `stall_timeout` (20 s) only lost time (room 31028:
the robot slid along a wall away from the way back's first point for 20 s)."""


class Navigation:
    """The navigate phase of `ExploreLevel`; its state is the level's (set in its
    `__init__`)."""

    def _navigate(self, percept: Percept) -> Proposal:
        grid = self.grid
        assert grid is not None
        pose = percept.pose
        here = self._sector_here(pose.x, pose.y)
        if grid.state(here) is SectorState.UNMARKED:
            grid.set_state(here, SectorState.FREE)  # step 7: visited
        seen = self._unknown_obstacle_ahead(percept)
        if seen is not None:
            self._retrace = []
            self._walk = None
            return self._start_circle(percept, seen)
        if self._walk is not None:
            return self._wall_walk(percept)
        if self._retrace:
            return self._follow_retrace(percept)
        if self._target is None or grid.state(self._target) is not SectorState.UNMARKED:
            if not self._plan(here, percept.time) and not self._retry(here, percept.time):
                grid.mark_unreachable_from(here)  # what no path reaches: every sector marked
                return self._finish(percept, True, "every sector is marked")
            if self._retrace:
                return self._follow_retrace(percept)
        if percept.time - self._target_since > self.settings.target_timeout:
            return self._give_up_target(percept, "explore: target given up")
        while len(self._waypoints) > 1 and self._waypoints[0] == here:
            self._waypoints.pop(0)  # entering a waypoint's sector is enough on the way
        cx, cy = grid.centre(self._waypoints[0])
        if self._stalled(self._waypoints[0], math.hypot(pose.x - cx, pose.y - cy),
                         percept.time):
            self.stalled += 1
            return self._give_up_target(percept, "explore: no progress, target given up")
        if math.hypot(pose.x - cx, pose.y - cy) <= grid.size / 4:
            self._waypoints.pop(0)  # near the target's centre: its sensors have seen it
            if not self._waypoints:
                self._target = None
            return Proposal(STOP, fired="explore: sector reached")
        occupied = self._target_seen_occupied(percept) if len(self._waypoints) == 1 else None
        if occupied is not None and not self._unexplained(*occupied):
            grid.set_state(self._target, SectorState.OBSTACLE)
            self._target = None
            self._dither = None
            return Proposal(STOP, fired="explore: target seen occupied")
        if self._dithering(percept, self._waypoints[0], math.hypot(pose.x - cx, pose.y - cy)):
            self.watch.why = DITHER_WHY
            return self._recover(percept)
        self.goal_level.goal = Goal(cx, cy)
        proposal = self.goal_level.propose(percept)
        if proposal is None or proposal.fired == ARRIVED:
            return Proposal(STOP, fired="explore: sector reached")
        self._proposed = proposal.command
        return labelled(proposal, "goal")

    def _dithering(self, percept: Percept, waypoint: tuple[int, int], distance: float) -> bool:
        """Whether the robot has got no `STALL_PROGRESS_MM` nearer `waypoint` for `DITHER_S`
        seconds while the goal level and the avoid level overriding it took turns
        `DITHER_SWITCHES` times in those seconds."""
        overridden = self._proposed is not None and percept.command != self._proposed
        self._proposed = None
        now = percept.time
        state = self._dither
        if state is None or state[0] != waypoint or distance < state[2] - STALL_PROGRESS_MM:
            self._dither = (waypoint, now, distance, [], overridden)
            return False
        _, since, closest, switches, before = state
        if overridden != before:
            switches.append(now)
        while switches and switches[0] < now - DITHER_S:
            switches.pop(0)
        self._dither = (waypoint, since, closest, switches, overridden)
        return now - since >= DITHER_S and len(switches) >= DITHER_SWITCHES

    def _give_up_target(self, percept: Percept, why: str) -> Proposal:
        """The target sector cannot be reached: unreachable, and the next one is planned.
        It gets one more try later (`_retry`) unless a sensor sees something in it or
        beside it (a wall between the robot and the target)."""
        assert self.grid is not None and self._target is not None
        self.grid.set_state(self._target, SectorState.UNREACHABLE)
        i, j = self._target
        around = [(i, j), (i + 1, j), (i, j + 1), (i - 1, j), (i, j - 1)]
        tries = 2 if self._seen_in(percept, *around) else 1
        self._tried[self._target] = self._tried.get(self._target, 0) + tries
        self.given_up += 1
        self._target = None
        return Proposal(STOP, fired=why)

    def _stalled(self, waypoint: tuple[int, int], distance: float, now: float) -> bool:
        """Whether the robot has got no nearer `waypoint` for `stall_timeout` seconds."""
        towards, closest, since = self._progress
        if waypoint != towards or distance < closest - STALL_PROGRESS_MM:
            self._progress = (waypoint, distance, now)
            return False
        return now - since > self.settings.stall_timeout

    def _plan(self, here: tuple[int, int], now: float) -> bool:
        grid = self.grid
        assert grid is not None
        way_in = self._way_in(here)
        path = None
        if way_in != here and self._jumps_failed and self._start_retrace(now):
            return True
        if way_in != here and here in self._jumps_failed:
            # driving straight out of these wall sectors to the nearest passable one failed
            # once: across them sector by sector instead, so a wrong step can be blocked
            path = grid.path_through_walls(here)
        if path is None:
            path = grid.path_to_nearest_unmarked(way_in)
        if path is None:  # cut off by wall sectors: across them, where the robot has been
            path = grid.path_through_walls(here)
        if path is None:
            return False
        self._target = path[-1]
        self._waypoints = path[1:] or [path[0]]
        self._target_since = now
        self._progress = (None, math.inf, now)
        self._dither = None
        return True

    def _start_retrace(self, now: float) -> bool:
        """Plan a way back along the robot's own path (`Trail`) to where it can step into a
        region of passable sectors that holds an unmarked one: the way out of wall sectors
        where a straight drive failed. False when there is none, or going back failed
        `MAX_RETRACE_FAILURES` times already."""
        grid = self.grid
        assert grid is not None
        if self._retrace_failures >= MAX_RETRACE_FAILURES:
            return False
        regions = grid.unmarked_regions(RETRACE_MIN_REGION)
        if not regions:
            return False

        def way_into(point: tuple[float, float]) -> tuple[int, int] | None:
            """The sector of such a region that the robot at `point` steps into."""
            sector = grid.sector_of(*point)
            if sector is None or sector in regions:
                return sector
            i, j = sector
            return next((n for n in ((i + 1, j), (i, j + 1), (i - 1, j), (i, j - 1))
                         if n in regions and not grid.step_blocked(sector, n)), None)

        route = self.trail.route(lambda p: way_into(p) is not None)
        if route is None:
            return False
        self._retrace = route
        self._retrace_into = way_into(route[-1])
        self._retrace_since = now
        self._target = None
        self._waypoints = []
        return True

    def _follow_retrace(self, percept: Percept) -> Proposal:
        """Drive point by point along the route `_start_retrace` planned; at its end the
        sector planner takes over. No point reached in `RETRACE_PATIENCE_S` ends it."""
        pose = percept.pose
        route = self._retrace
        ahead = [k for k in range(min(RETRACE_LOOKAHEAD, len(route)))
                 if math.hypot(route[k][0] - pose.x, route[k][1] - pose.y) <= RETRACE_REACH_MM]
        if ahead:
            del route[:ahead[-1] + 1]
            self._retrace_since = percept.time
            if not route:
                return self._step_into_region(percept.time)
        if percept.time - self._retrace_since > RETRACE_PATIENCE_S:
            self._retrace = []
            self._retrace_failures += 1
            return Proposal(STOP, fired="explore: no way back along its path")
        self.goal_level.goal = Goal(*route[0])
        proposal = self.goal_level.propose(percept)
        if proposal is None or proposal.fired == ARRIVED:
            del route[0]
            if not route:
                return self._step_into_region(percept.time)
            return Proposal(STOP, fired="explore: back along its path")
        return labelled(proposal, "way back")

    def _step_into_region(self, now: float) -> Proposal:
        """At the end of a way back: the plan goes on from the region's sector beside it
        (a way back that leads nowhere counts as failed: the next plan must not be the same
        way back again, for ever)."""
        grid = self.grid
        assert grid is not None and self._retrace_into is not None
        path = grid.path_to_nearest_unmarked(self._retrace_into)
        if path is None:
            self._retrace_failures += 1
        else:
            self._target = path[-1]
            self._waypoints = path
            self._target_since = now
            self._progress = (None, math.inf, now)
            self._dither = None
        return Proposal(STOP, fired="explore: back along its path")

    def _retry(self, here: tuple[int, int], now: float) -> bool:
        """Nothing left to plan for: the targets given up once get one more try, from
        wherever the robot is now (a target given up from one side, as the robot stuck at a
        vertex on the way, can often be reached from another), and so do the steps blocked
        on the way (`SectorGrid.block_step`), once. True when one was planned."""
        grid = self.grid
        assert grid is not None
        again = [s for s, n in self._tried.items()
                 if n == 1 and grid.state(s) is SectorState.UNREACHABLE]
        if not self._steps_retried and grid.unblock_steps():
            # the steps blocked on the way were guesses too: they get one more try as well
            self._steps_retried = True
            if not again:
                return self._plan(here, now)
        if not again:
            return False
        for sector in again:
            grid.set_state(sector, SectorState.UNMARKED)
            self._tried[sector] = 2  # given up again, it stays unreachable
        return self._plan(here, now)

    def _seen_in(self, percept: Percept, *sectors: tuple[int, int]) -> bool:
        """Whether a sensor sees something within `detect` mm inside one of `sectors`."""
        grid = self.grid
        assert grid is not None
        return any(reading.distance <= self.settings.detect
                   and grid.sector_of(*reading.end()) in sectors
                   for reading in readings_from_percept(percept, self.body))

    def _way_in(self, here: tuple[int, int]) -> tuple[int, int]:
        """Where a path may start: the robot's sector, unless it lies among wall sectors
        with no passable neighbour (as after following the outer wall, in a corner); then
        the nearest passable sector the straight line to which crosses no unreachable one
        (the inside of an obstacle gone round), which the goal level drives to straight."""
        grid = self.grid
        assert grid is not None
        i, j = here
        around = [(i, j), (i + 1, j), (i, j + 1), (i - 1, j), (i, j - 1)]
        if any(grid.contains(s) and grid.passable(s) for s in around):
            return here
        hx, hy = grid.centre(here)
        passable = [(a, b) for a in range(grid.columns) for b in range(grid.rows)
                    if grid.passable((a, b))]
        for sector in sorted(passable, key=lambda s: math.dist(grid.centre(s), (hx, hy))):
            line = grid.sectors_on_path([(hx, hy), grid.centre(sector)])
            if not any(grid.state(s) is SectorState.UNREACHABLE for s in line):
                return sector
        return here  # every straight way out crosses an obstacle's inside: sector by sector

    def _sector_here(self, x: float, y: float) -> tuple[int, int]:
        """The robot's sector; the nearest one when odometry has it outside the array."""
        grid = self.grid
        assert grid is not None
        found = grid.sector_of(x, y)
        if found is not None:
            return found
        i = min(max(int((x - grid.x0) // grid.size), 0), grid.columns - 1)
        j = min(max(int((y - grid.y0) // grid.size), 0), grid.rows - 1)
        return (i, j)

    def _target_seen_occupied(self, percept: Percept) -> tuple[float, float] | None:
        """Where a sensor sees something at the target sector's centre (within the robot's
        radius of it), once the robot is within 1.5 sectors of it; None otherwise. Something
        there stands where the robot was to go."""
        grid = self.grid
        assert grid is not None and self._target is not None
        cx, cy = grid.centre(self._target)
        pose = percept.pose
        if math.hypot(pose.x - cx, pose.y - cy) > 1.5 * grid.size:
            return None
        for reading in readings_from_percept(percept, self.body):
            if reading.distance <= self.settings.detect:
                seen = reading.end()
                if math.hypot(seen[0] - cx, seen[1] - cy) < self.body.radius:
                    return seen
        return None
