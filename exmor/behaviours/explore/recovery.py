"""What the exploration does when its `ProgressWatch` sees no progress: a plan of each
phase's own, and the recovery's moves (`Recovery`, a part of `ExploreLevel`; docs/explore.md).
"""

from __future__ import annotations

import math

from exmor.behaviours.command import STOP, MotionCommand
from exmor.behaviours.explore.labels import labelled
from exmor.behaviours.explore.navigation import DITHER_WHY
from exmor.behaviours.explore.picture import Phase
from exmor.behaviours.explore.sectors import SectorState
from exmor.behaviours.levels import Proposal
from exmor.behaviours.percept import Percept, Pose

STRAIGHT_LIMIT_MM = 2500.0
"""Following the outer wall, driving straight (within 20°) farther than this with no reading
changing is taken for pushing (the generated rooms' walls reach 1000 mm; along a longer
wall the readings usually change, `ProgressWatch`, but not always: with ideal sensors the
follower held a wall of room 260011, 1818 x 1887 mm, at one reading for 1.5 m, the limit
then, and its odometry was taken back 1.5 m; coverage 0.34). Rooms up to about 2.6 m."""

MAX_RECOVERIES = 3
"""A phase that had to recover this often gives up with its reason (the outer wall: the
exploration ends; a circle or a target: that obstacle or sector only)."""

RECOVERY_BACK_S = 1.0
RECOVERY_TURN = (1.5, MotionCommand(0.0, 60.0))
RECOVERY_DRIVE_S = 2.0
"""The recovery's move: first back a little (away from whatever it touches: the twin's
body, like a real one held by its wheels, does not slide along a vertex it touches, and
turning on the spot or driving on leaves it touching), then a quarter turn to the right
(away from the followed wall on the left), then straight on for a while, so the next plan
starts somewhere else."""


STUCK_SPOT_COUNT = 3
STUCK_SPOT_MM = 60.0
"""Navigating, this many recoveries in a row within this distance of one place, for more
than one target: the way from there is blocked by something the sectors do not show (an
e-puck, 70 mm wide, wedged between a black pillar it sees only very near and the wall, room
25002 with noise: 20 targets given up there one after another, 200 s). One target's own
recoveries do not count so: in the labyrinth the Khepera's three for its last target were
followed by a walk that made the exploration 24 s longer."""

WALK_MM = 300.0
WALK_S = 30.0
MAX_WALKS = 4
"""Then the wall follower takes the robot this far along the wall (at most this long), once
from one place and at most this many times in one exploration (in the labyrinth the
e-puck, too large for many ways among 80 mm sectors, came back to where it walked from
and walked again, four times: 125 s to 198 s)."""

CLEAR_MM = 45.0
"""A recovery's move passes the avoid level only while nothing is seen nearer than this in
its direction: farther than the 1 s of backing off (40 mm) goes."""

REAR_STOP_MM = 15.0
"""A back-off ends when a rear sensor sees something this near."""
FRONT_SENSORS = (1, 2, 3, 4)
REAR_SENSORS = (6, 7)


class Recovery:
    """The recovery plans of `ExploreLevel`; their state is the level's (set in its
    `__init__`)."""

    def _recover(self, percept: Percept) -> Proposal:
        """The watch says this phase makes no progress: a plan of the phase's own."""
        phase, why, pushed_from = self.phase, self.watch.why, self.watch.pushed_from
        dither = why == DITHER_WHY
        self.watch.reset()
        self._dither = None
        before = sum(1 for r in self.recoveries if r["phase"] == phase.value)
        event: dict[str, object] = {"time": round(percept.time, 1), "phase": phase.value,
                                    "why": why}
        self.recoveries.append(event)
        pose = percept.pose
        if pushed_from is not None:  # it has been there all the while: odometry back
            self.pose_correction = Pose(pushed_from[0], pushed_from[1], pose.heading)
            event["odometry_back_mm"] = round(math.dist(pushed_from, (pose.x, pose.y)))
            pose = self.pose_correction
        if phase is Phase.SEEK:  # wedged, or turning between walls: take the wall that is here
            event["plan"] = "follow the wall here"
            self._escaping = False
            self.phase = Phase.OUTER
            self.follower.max_length = 20_000.0
            self.follower.tracker = None
            self._align_since = percept.time
            return Proposal(STOP, fired="explore: stuck seeking, follow the wall here")
        if phase is Phase.OUTER:
            if before + 1 >= MAX_RECOVERIES:
                event["plan"] = "give up"
                return self._finish(percept, False, f"the outer wall could not be followed: "
                                    f"stuck {before + 1} times (last: {why})")
            event["plan"] = "turn away, drive on, follow the wall afresh"
            self.follower.tracker = None  # the loop starts again where the moves end
            return self._start_moves(percept, "stuck following the wall")
        grid = self.grid
        assert grid is not None
        if self._retrace:  # the old path is off where the odometry has it now
            self._retrace = []
            self._retrace_failures += 1
            event["plan"] = "leave the way back along its path, navigate on"
            return self._start_moves(percept, "stuck navigating", back_only=dither)
        if self._walk is not None:
            self._walk = None
            event["plan"] = "leave the walk along the wall, navigate on"
            return self._start_moves(percept, "stuck navigating", back_only=dither)
        if phase is Phase.CIRCLE:  # cannot get round: what was followed is one obstacle
            event["plan"] = "mark the obstacle as far as it was followed, navigate on"
            tracker = self.follower.tracker
            points = [] if tracker is None else _until(tracker.points, pushed_from)
            loop = grid.sectors_on_path(points)
            if tracker is not None:
                self.loops.append(dict(tracker.summary(), sectors=len(set(loop)), stuck=True))
            reach = self.body.radius + grid.size / 2
            blocked = [grid.sector_of(*self._circle_point),
                       grid.sector_of(pose.x + reach * math.cos(pose.heading),
                                      pose.y + reach * math.sin(pose.heading))]
            grid.mark([*loop, *(b for b in blocked if b is not None)], SectorState.OBSTACLE)
            self._circled |= set(loop)
            self.phase = Phase.NAVIGATE
            self._target = None
            return self._start_moves(percept, "stuck circling")
        # target after target failing at one place: what blocks the way from there is
        # something the sectors do not show; after this recovery's own plan the wall
        # follower takes the robot elsewhere first (`_walk_on`)
        walk = phase is Phase.NAVIGATE and self._stuck_here_again(pose)
        if dither and self._target is not None and self._target not in self._dithered:
            # sliding along a wall towards a target behind it, or wedged at a vertex: back
            # off and try on; the second time the target is given up
            self._dithered.add(self._target)
            event["plan"] = "back off, try on"
            return self._walk_on(percept, event, walk, back_only=True)
        # navigating: the waypoint it cannot get to is a gap too narrow to pass only where
        # a sensor shows something; else the avoid level kept it off a wall nearby
        event["plan"] = "the target is given up"
        blocked = self._waypoints[0] if self._waypoints else None
        if blocked is not None and blocked != self._target and grid.passable(blocked) \
                and self._seen_in(percept, blocked):
            grid.set_state(blocked, SectorState.OBSTACLE)
            event["plan"] = "the blocked waypoint, where something is seen, becomes " \
                            "obstacle, the target is given up"
        elif blocked is not None and self._target is not None:
            # A way across wall sectors is a guess (the target may lie round the tip of a
            # thin wall, room 12003): a wrong step is not taken again, and a straight drive
            # out of wall sectors that failed is not tried again from there. The target is
            # kept, once, and the way to it planned afresh: a robot too large for the way
            # (an e-puck among 80 mm sectors) would otherwise try way after way to it.
            here = self._sector_here(pose.x, pose.y)
            crossing = SectorState.OBSTACLE in (grid.state(here), grid.state(blocked))
            next_to = abs(here[0] - blocked[0]) + abs(here[1] - blocked[1]) == 1
            keep = self._target not in self._rerouted
            if crossing and next_to and not grid.step_blocked(here, blocked):
                grid.block_step(here, blocked)
                event["plan"] = "the step into the waypoint's sector is blocked, " + (
                    "the way to the target planned afresh" if keep else "the target is given up")
            elif not next_to and self._way_in(here) != here and here not in self._jumps_failed:
                self._jumps_failed.add(here)
                event["plan"] = "no straight drive out of these wall sectors again, " + (
                    "the way to the target planned across them" if keep
                    else "the target is given up")
            else:
                keep = False
            if keep:
                self._rerouted.add(self._target)
                self._target = None
        self._walk_on(percept, event, walk, back_only=dither)
        if self._target is None:
            return Proposal(STOP, fired="explore: no progress")
        self.stalled += 1
        return self._give_up_target(percept, "explore: no progress, target given up")

    def _stuck_here_again(self, pose: Pose) -> bool:
        """Note this recovery's place and target; whether it is the `STUCK_SPOT_COUNT`-th
        in a row of the navigate phase within `STUCK_SPOT_MM` of one place, for more than
        one target (one target's recoveries, backing off and trying another way, are its
        own business), no walk along the wall began there before, and fewer than
        `MAX_WALKS` did anywhere."""
        spots = self._stuck_spots
        spots.append((pose.x, pose.y, self._target))
        del spots[:-STUCK_SPOT_COUNT]
        if len(spots) < STUCK_SPOT_COUNT or len(self._walked_from) >= MAX_WALKS:
            return False
        here = (pose.x, pose.y)
        if any(math.dist(spot[:2], here) > STUCK_SPOT_MM for spot in spots):
            return False
        if len({spot[2] for spot in spots}) < 2:
            return False
        if any(math.dist(spot, here) <= STUCK_SPOT_MM for spot in self._walked_from):
            return False  # a walk from here led back here: it does not help at this place
        spots.clear()
        return True

    def _walk_on(self, percept: Percept, event: dict[str, object], walk: bool,
                 back_only: bool) -> Proposal:
        """The recovery's moves; when `walk`, only backing off, then the walk along the
        wall (and the event says so)."""
        if not walk:
            return self._start_moves(percept, "stuck navigating", back_only=back_only)
        pose = percept.pose
        self._walked_from.append((pose.x, pose.y))
        self._walk = (percept.time, 0.0, (pose.x, pose.y))
        event["plan"] = (f"{event['plan']}; stuck here {STUCK_SPOT_COUNT} times: first "
                         f"follow the wall on the left for {WALK_MM:g} mm")
        return self._start_moves(percept, "stuck navigating", back_only=True)

    def _wall_walk(self, percept: Percept) -> Proposal:
        """Follow the wall on the left (the exploration's wall follower) for `WALK_MM`, or
        `WALK_S` seconds at most; then the plan starts afresh from where it ends."""
        assert self._walk is not None
        since, walked, (x, y) = self._walk
        pose = percept.pose
        walked += math.hypot(pose.x - x, pose.y - y)
        if walked >= WALK_MM or percept.time - since > WALK_S:
            self._walk = None
            return Proposal(STOP, fired="explore: walked along the wall")
        self._walk = (since, walked, (pose.x, pose.y))
        proposal = Proposal.of(self.follower.controller.decide(percept.inputs()))
        if proposal is None:  # a silent follower: on straight until a wall turns up
            return Proposal(MotionCommand(self.forward_speed, 0.0), fired="explore: wall walk")
        return labelled(proposal, "wall walk")

    def _straight_limit(self) -> float | None:
        """How far a wall follower may drive straight: farther than the room's longest
        wall (known once the outer wall's loop built the grid; else `STRAIGHT_LIMIT_MM`)
        is pushing into a vertex no sensor sees while the odometry runs on."""
        if self.phase not in (Phase.OUTER, Phase.CIRCLE):
            return None
        if self.grid is None:
            return STRAIGHT_LIMIT_MM
        return self.grid.size * (max(self.grid.columns, self.grid.rows) + 2)

    def _start_moves(self, percept: Percept, why: str, back_only: bool = False) -> Proposal:
        """The recovery's moves (only backing off, when the next plan turns the robot
        anyway: navigating on to the next target)."""
        turn_s, turn = RECOVERY_TURN
        back = percept.time + RECOVERY_BACK_S
        self._moves = [(back, MotionCommand(-self.forward_speed, 0.0), f"{why}, back off")]
        if not back_only:
            self._moves += [(back + turn_s, turn, f"{why}, turn away"),
                            (back + turn_s + RECOVERY_DRIVE_S,
                             MotionCommand(self.forward_speed, 0.0), f"{why}, drive on")]
        return self._recovery_move(percept)

    def _recovery_move(self, percept: Percept) -> Proposal:
        while self._moves and (percept.time >= self._moves[0][0]
                               or backed_against(self._moves[0][1], percept.distances)):
            self._moves.pop(0)
        if not self._moves:
            self.watch.reset()
            return Proposal(STOP, fired="explore: recovered")
        _, command, label = self._moves[0]
        return Proposal(command, fired=f"explore: {label}",
                        over_avoid=move_is_clear(command, percept.distances))


def move_is_clear(command: MotionCommand, distances: tuple[float, ...]) -> bool:
    """Whether a recovery's move may pass the avoid level this tick: a turn on the spot
    always (a round body turning in place touches nothing new), backing off while the rear
    sensors see nothing within `CLEAR_MM`, driving on while the front ones do not. In a
    passage hardly wider than two robots both sides read near, the avoid level turns the
    robot left and right on the spot for ever, and a recovery it vetoes never moves it out
    (room 8040, ideal: 700 s in a 118 mm gap between a pillar and the wall)."""
    if command.v == 0.0:
        return True
    sensors = REAR_SENSORS if command.v < 0 else FRONT_SENSORS
    return all(distances[k] > CLEAR_MM for k in sensors)


def backed_against(command: MotionCommand, distances: tuple[float, ...]) -> bool:
    """Whether backing off must end now: a rear sensor sees something within
    `REAR_STOP_MM`. The avoid level guards only the front, so a back-off it is left to
    (`move_is_clear`) would push the robot into what is behind it (an e-puck, whose rear
    sensors look 29° off straight back, backed into a wall 222 times in one exploration)."""
    return command.v < 0 and any(distances[k] <= REAR_STOP_MM for k in REAR_SENSORS)


def _until(points: list[tuple[float, float]],
           end: tuple[float, float] | None) -> list[tuple[float, float]]:
    """`points` up to the one nearest `end` (all of them when `end` is None): a path without
    what the odometry ran on while the robot pushed."""
    if end is None or not points:
        return points
    last = min(range(len(points)), key=lambda k: math.dist(points[k], end))
    return points[:last + 1]

