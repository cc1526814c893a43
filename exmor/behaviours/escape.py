"""The goal level's way out: follow the obstacle's outline until the goal is open again.

The goal rules and the avoid rules know only "towards the goal" and "away from what is
near". Where an obstacle stands between the robot and the goal, with a sharp vertex or a
concave side towards it, the two take turns for ever: the goal rules turn towards the goal,
into the obstacle, the avoid rules turn away, and so on many times a second. The bug
algorithms (Lumelsky and Stepanov) get out of this by following the obstacle's boundary
until leaving it brings the robot nearer the goal. `OutlineEscape` does the same with what a
Khepera knows (odometry and its IR distances):

- it *starts* when for `trigger` seconds the goal got no `progress` mm nearer than the best
  so far while something is within `near` mm and, within those seconds, stood in the goal's
  way or the robot stayed on one spot (the goal rules turning it towards the goal, the
  avoid rules away from an obstacle beside it); within `home` mm of the goal, where the
  goal rules finish on their own, only staying on one spot starts one, and not within
  `settle` mm, where the robot turns to the goal heading;
- it *follows* the outline with the obstacle on the side where the sensors see it nearer,
  with the shipped left-hand wall follower (mirrored for the right hand); wedged against a
  vertex (the avoid level keeps overriding the follower, or one of its rules drives for
  8 s without a break), or at an inner corner while steering towards the outline, it first
  turns on the spot away from the obstacle;
- it *leaves* (Bug2-like) once the robot is `leave_gain` mm nearer the goal than where the
  escape began and no sensor within 50° of the goal's bearing sees anything nearer than the
  goal, or once within `home` mm of the goal (one begun that near: after 30 mm of outline
  with the goal's direction free, or within `settle` mm), or when it lost the outline for
  6 s; one that lost it farther from the goal than it began led the wrong way, and every
  later escape to that goal goes the other way round;
- it *turns back* when the outline leads farther from the goal than where the escape began,
  by `away` mm (200) for the first escape to a goal, twice that for the second, four times
  for the third, and so on: the goal rules drive again, and the next escape goes the other
  way round (a doubling search, as on the "cow path" problem: which way round is shorter is
  unknown, so each is tried in turn, for ever farther; without it, room 43016's first
  escape followed the arena's wall round the whole room until the time limit);
- it *gives up* after `max_length` mm of outline (the goal may be unreachable, or the
  odometry lost): the goal rules drive again, and later escapes go the other way round,
  turning first until the obstacle is beside the robot on that side.

It is on by default and a user switches it off with the options' `goal.escape = false`
(or `exmor run --no-escape`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from exmor.behaviours.command import MotionCommand
from exmor.behaviours.controllers import ControlOutput, Controller
from exmor.behaviours.percept import Goal, Percept
from exmor.body import KHEPERA_I, Body

LEFT, RIGHT = "left", "right"

AWAY, BESIDE = "away", "beside"


def other_side(side: str) -> str:
    """LEFT for RIGHT and RIGHT for LEFT."""
    return RIGHT if side == LEFT else LEFT


_MIRROR = (5, 4, 3, 2, 1, 0, 7, 6)
"""Sensor i of the robot seen in a mirror (left and right swapped) is sensor _MIRROR[i]."""

TURN_AWAY_DEG = 60.0
"""A turn away from the obstacle, on the spot, is at least this large ..."""

TURN_AWAY_S = 3.0
"""... and lasts at most this long."""

TURN_RATE = 90.0
"""deg/s of that turn."""


def turn_away_from(side: str) -> MotionCommand:
    """On the spot (always free for a round body), away from an obstacle on `side`."""
    return MotionCommand(0.0, TURN_RATE if side == LEFT else -TURN_RATE)  # right-positive


WEDGE_WINDOW_S = 3.0
WEDGE_OVERRIDES = 3
"""The follower is wedged (against a vertex its sensors miss, its wheels pushing in vain)
when the avoid level overrode it this many separate times within WEDGE_WINDOW_S ..."""

SAME_RULE_S = 8.0
"""... or when one rule of the follower drove for this long without a break: no outline of
the shipped worlds is that long and that straight, but a vertex between two sensor cones
looks like a straight wall beside the robot."""

LOST_S = 6.0
"""An outline none of the six front sensors has seen for this long is lost: the goal
rules drive again (and bring the robot back to the obstacle, if it is still in the way).
Round the tip of a thin wall the follower curves on with nothing in view for seconds; at
3 s the escape gave up there again and again (room 42005: 100 s to a goal just behind a
wall's tip); 5-8 s reach the same goals in the generated rooms, the shipped worlds'
figures are unchanged."""

GOAL_CONE_DEG = 50.0
"""The goal's direction is free when no sensor within this angle of it sees anything nearer
than the goal ..."""

BLOCKED_CONE_DEG = 30.0
"""... and blocked when a sensor within this angle of it does: an obstacle in the goal's way
starts an escape, a wall beside the way does not, unless the robot stays on one spot:"""

CORNER_MARGIN_MM = 5.0
"""A wall ahead this little beyond `near` is one the avoid rules react to within a tick or
two; one farther ahead leaves the follower time to turn by itself."""

SPOT_MM = 15.0
"""A robot whose centre stayed within this distance of one point for the trigger's seconds
stays on one spot."""


class MirroredController:
    """A controller seen in a mirror: a left-hand wall follower becomes a right-hand one.
    The inputs are swapped left for right (and angles negated), the turn it commands too."""

    def __init__(self, controller: Controller) -> None:
        self.controller = controller
        self.name = f"{controller.name} (mirrored)"

    @property
    def reads(self) -> frozenset[str]:
        return self.controller.reads

    def decide(self, inputs: Mapping[str, float]) -> ControlOutput | None:
        mirrored = dict(inputs)
        for prefix in ("ir", "raw", "amb"):
            for i, j in enumerate(_MIRROR):
                key = f"{prefix}{j}"
                if key in inputs:
                    mirrored[f"{prefix}{i}"] = inputs[key]
        for key in ("phi", "alpha", "beta"):
            if key in inputs:
                mirrored[key] = -inputs[key]
        output = self.controller.decide(mirrored)
        if output is None:
            return None
        command = MotionCommand(output.command.v, -output.command.phi)
        return ControlOutput(command, output.fired, output.visited)


@dataclass(frozen=True)
class EscapeSettings:
    trigger: float = 4.0  # s without getting `progress` mm nearer the goal, at an obstacle
    progress: float = 30.0  # mm
    near: float = 60.0  # mm: an obstacle this near is "at" the robot; and the goal cone's reach
    leave_gain: float = 30.0  # mm nearer the goal than where the escape began, to leave
    max_length: float = 2000.0  # mm of outline (odometry) before giving up
    away: float = 200.0  # mm farther from the goal than where it began: the first escape
    # to a goal leads away there (each later one may lead twice as far as the one before)
    home: float = 70.0  # mm: this near the goal the goal rules finish on their own ...
    settle: float = 10.0  # mm: ... unless they stay on one spot farther than this (as the
    # goal options' default distance_tolerance and the named rho value `arrived`)


@dataclass
class EscapeEpisode:
    """One escape, for the run's result."""

    start: float
    side: str
    rho_start: float
    end: float | None = None
    rho_end: float | None = None
    outcome: str | None = None  # "left the outline", "led away", "gave up", ...
    length: float = 0.0
    turns: int = 0  # turns away from a vertex the robot was wedged against

    def to_json(self) -> dict:
        return {"start": round(self.start, 2),
                "end": None if self.end is None else round(self.end, 2),
                "side": self.side, "rho_start": round(self.rho_start, 1),
                "rho_end": None if self.rho_end is None else round(self.rho_end, 1),
                "length": round(self.length, 1), "turns": self.turns,
                "outcome": self.outcome}


@dataclass
class OutlineEscape:
    """Watches the goal level's progress and, when it stalls at an obstacle, follows the
    obstacle's outline (see the module's docstring)."""

    follower: Controller  # the left-hand wall follower
    settings: EscapeSettings = field(default_factory=EscapeSettings)
    enabled: bool = True  # off: the goal rules always drive (the options' goal.escape)
    episodes: list[EscapeEpisode] = field(default_factory=list)
    body: Body = KHEPERA_I  # the robot's: where its sensors look

    def __post_init__(self) -> None:
        self._mirrored = MirroredController(self.follower)
        self._directions = self.body.directions_deg  # asked every tick of an escape
        self._goal: Goal | None = None
        self._best = math.inf
        self._best_time = 0.0
        self._last_xy: tuple[float, float] | None = None
        self._proposed: MotionCommand | None = None  # what the escape asked for last tick
        self._overrides: list[float] = []  # when the avoid level took over from it
        self._was_overridden = False
        self._turn_from: tuple[float, float] | None = None  # (time, heading) of a turn away
        self._turn_kind = AWAY  # what ends that turn (see _turn_away)
        self._rule: tuple[str | None, float] = (None, 0.0)  # the follower's rule, since when
        self._side: str | None = None  # the way round since one failed for this goal
        self._tries = 0  # escapes begun for this goal
        self._seen = 0.0  # when the outline was last seen
        self._blocked_at = -math.inf  # when something last stood in the goal's way
        self._spot = (-math.inf, 0.0, 0.0)  # (since when, x, y): the spot the robot is on

    @property
    def active(self) -> EscapeEpisode | None:
        """The escape going on now, if any."""
        if self.episodes and self.episodes[-1].end is None:
            return self.episodes[-1]
        return None

    def propose(self, percept: Percept, rho: float, alpha: float) -> ControlOutput | None:
        """The outline follower's command while escaping, else None (the goal rules
        drive). `rho` and `alpha` are the goal's distance and bearing (right positive)."""
        output = self._decide(percept, rho, alpha)
        self._proposed = None if output is None else output.command
        return output

    def _decide(self, percept: Percept, rho: float, alpha: float) -> ControlOutput | None:
        now = percept.time
        if not self.enabled:
            self.end(now, rho, "switched off")
            return None
        if percept.goal != self._goal:  # a new goal: a new start
            self._goal = percept.goal
            self._best, self._best_time = rho, now
            self._side = None
            self._tries = 0
            self.end(now, rho, "the goal changed")
        episode = self.active
        if episode is None:
            if not self._goal_open(percept.distances, rho, alpha, BLOCKED_CONE_DEG):
                self._blocked_at = now
            if rho <= self._best - self.settings.progress:
                self._best, self._best_time = rho, now
            since, sx, sy = self._spot
            x, y = percept.pose.x, percept.pose.y
            if (x - sx) ** 2 + (y - sy) ** 2 > SPOT_MM ** 2:
                self._spot = since, sx, sy = now, x, y
            settings = self.settings
            trigger = settings.trigger
            on_spot = now - since >= trigger
            if now - self._best_time < trigger or min(percept.distances) >= settings.near \
                    or rho <= settings.settle or (rho <= settings.home and not on_spot) \
                    or (now - self._blocked_at > trigger and not on_spot):
                return None
            episode = self._begin(percept, rho)
        else:
            x, y = percept.pose.x, percept.pose.y
            lx, ly = self._last_xy
            episode.length += math.hypot(x - lx, y - ly)
            self._last_xy = (x, y)
            settings = self.settings
            if episode.rho_start > settings.home:  # left where the goal rules finish alone
                done = rho <= settings.home or (rho <= episode.rho_start - settings.leave_gain
                                                and self._goal_open(percept.distances, rho,
                                                                    alpha))
            else:  # began that near, stuck on one spot: left once off it
                done = rho <= settings.settle or (episode.length >= 2 * SPOT_MM
                                                  and self._goal_open(percept.distances, rho,
                                                                      alpha))
            if done:
                self._leave(now, rho, "left the outline")
                return None
            if min(percept.distances[:6]) < math.inf:
                self._seen = now
            elif now - self._seen >= LOST_S:
                self._leave(now, rho, "lost the outline")
                if rho > episode.rho_start:  # it led away: the other way round from now on
                    self._side = other_side(episode.side)
                return None
            if rho > episode.rho_start + self.settings.away * 2.0 ** (self._tries - 1):
                self._leave(now, rho, "led away")
                self._side = other_side(episode.side)
                return None
            if episode.length >= self.settings.max_length:
                self._leave(now, rho, "gave up")
                self._side = other_side(episode.side)
                return None
        if self._wedged(percept) or now - self._rule[1] >= SAME_RULE_S:
            self._start_turn(percept, episode, AWAY)
            self._rule = (None, now)
        turn = self._turn_away(percept, episode)
        if turn is not None:
            return turn
        follower = self.follower if episode.side == LEFT else self._mirrored
        output = follower.decide(percept.inputs())
        if output is None:  # a silent follower: creep on until the outline turns up
            return ControlOutput(MotionCommand(40.0, 0.0), f"escape {episode.side}", ())
        if output.fired != self._rule[0]:
            self._rule = (output.fired, now)
        if self._into_corner(percept, episode, output.command):
            return ControlOutput(turn_away_from(episode.side), f"escape {episode.side} corner",
                                 output.visited)
        label = f"escape {episode.side} {output.fired}" if output.fired else \
            f"escape {episode.side}"
        return ControlOutput(output.command, label, output.visited)

    def _wedged(self, percept: Percept) -> bool:
        """Whether the avoid level keeps taking over from the follower: each time it does,
        the robot stands where the two of them push against each other."""
        if self._proposed is not None and self._turn_from is None:
            overridden = percept.command != self._proposed
            if overridden and not self._was_overridden:
                self._overrides.append(percept.time)
            self._was_overridden = overridden
        self._overrides = [t for t in self._overrides if t >= percept.time - WEDGE_WINDOW_S]
        if len(self._overrides) >= WEDGE_OVERRIDES:
            self._overrides = []
            return True
        return False

    def _start_turn(self, percept: Percept, episode: EscapeEpisode, kind: str) -> None:
        self._turn_from = (percept.time, percept.pose.heading)
        self._turn_kind = kind
        episode.turns += 1

    def _turn_away(self, percept: Percept, episode: EscapeEpisode) -> ControlOutput | None:
        """Turn on the spot (always free for a round body) away from the obstacle, for at
        most TURN_AWAY_S and at least TURN_AWAY_DEG, until nothing is ahead on the escape's
        side. A BESIDE turn (an escape begun with the obstacle on its other side) lasts
        until the sensor looking out to the escape's side sees the obstacle too."""
        if self._turn_from is None:
            return None
        since, heading = self._turn_from
        turned = abs(math.degrees(math.remainder(percept.pose.heading - heading, math.tau)))
        d = percept.distances
        ahead = (d[1], d[2], d[3]) if episode.side == LEFT else (d[4], d[3], d[2])
        near = self.settings.near
        kind = self._turn_kind
        done = turned >= TURN_AWAY_DEG and min(ahead) >= near
        if kind == BESIDE:
            done = done and (d[0] if episode.side == LEFT else d[5]) < near
        if done or percept.time - since >= TURN_AWAY_S:
            self._turn_from = None
            return None
        # Always away from the obstacle, which the avoid rules allow; for a BESIDE turn the
        # obstacle is on the other side, and turning away from it is the long way round.
        obstacle = other_side(episode.side) if kind == BESIDE else episode.side
        return ControlOutput(turn_away_from(obstacle), f"escape {episode.side} turn", ())

    def _into_corner(self, percept: Percept, episode: EscapeEpisode,
                     command: MotionCommand) -> bool:
        """Whether the follower steers towards its outline while the front sensor on the
        outline's side sees a wall ahead within CORNER_MARGIN_MM of `near` (an inner corner
        the avoid rules are about to react to). The robot must then turn away on the spot
        at once: the avoid rules keep turning the way the robot already turns, and would
        turn it round through the wall, leaving the outline on its other side."""
        reach = self.settings.near + CORNER_MARGIN_MM
        if episode.side == LEFT:
            return command.phi < 0 and percept.distances[2] < reach
        return command.phi > 0 and percept.distances[3] < reach

    def end(self, now: float, rho: float | None, outcome: str) -> None:
        """End an escape that goes on (the run ended, the goal changed)."""
        episode = self.active
        if episode is not None:
            episode.end, episode.rho_end, episode.outcome = now, rho, outcome

    def _begin(self, percept: Percept, rho: float) -> EscapeEpisode:
        d = percept.distances
        seen = LEFT if min(d[0], d[1], d[2]) <= min(d[3], d[4], d[5]) else RIGHT
        side = self._side or seen
        episode = EscapeEpisode(percept.time, side, rho)
        self._tries += 1
        # The other way round than the obstacle is seen: first turn until it is beside the
        # robot on that side (a follower that looks for it there would curve away from it).
        self._turn_from = None
        if side != seen:
            self._start_turn(percept, episode, BESIDE)
        self._rule = (None, percept.time)
        self._seen = percept.time
        self.episodes.append(episode)
        self._last_xy = (percept.pose.x, percept.pose.y)
        return episode

    def _leave(self, now: float, rho: float, outcome: str) -> None:
        self.end(now, rho, outcome)
        self._best, self._best_time = rho, now

    def _goal_open(self, distances: tuple[float, ...], rho: float, alpha: float,
                   cone: float = GOAL_CONE_DEG) -> bool:
        """No sensor within `cone` degrees of the goal's bearing sees anything near that
        is not beyond the goal."""
        near = min(self.settings.near, rho)
        if min(distances) >= near:  # nothing near at all: open whatever the bearing
            return True
        bearing = -alpha  # the sensors' directions are positive to the left
        for direction, distance in zip(self._directions, distances):
            off = abs(math.remainder(direction - bearing, 360.0))
            if off <= cone and distance < near:
                return False
        return True
