"""Finding the outer wall: a loop that went round nothing does not count as a wall's loop."""

from __future__ import annotations

import math

from exmor.behaviours import Goal, Pose
from exmor.behaviours.explore.level import ExploreLevel, Phase, wall_on_left
from exmor.behaviours.levels import GoalLevel
from tests.behaviours.helpers import NOTHING_SEEN, percept, says, silent


def test_a_follower_may_start_with_the_wall_on_its_left_not_ahead_or_on_its_right_only():
    far = list(NOTHING_SEEN)
    assert wall_on_left(tuple(far), 60.0)  # nothing near: the follower finds a wall itself
    left = list(far)
    left[0] = 45.0
    assert wall_on_left(tuple(left), 60.0)
    right = list(far)
    right[5] = 45.0
    assert not wall_on_left(tuple(right), 60.0)  # it would curve left into free space
    ahead = list(left)
    ahead[2] = 40.0
    assert not wall_on_left(tuple(ahead), 60.0)  # met head on: turn first
    in_sight = list(far)
    in_sight[1], in_sight[2] = 67.0, 65.0  # seen, but beyond what the follower reacts to
    assert not wall_on_left(tuple(in_sight), 60.0)  # it would curve left along that wall
    in_sight[0] = 45.0
    assert wall_on_left(tuple(in_sight), 60.0)  # the wall near on the left: it follows


def test_a_small_loop_with_the_wall_out_of_sight_is_no_obstacle_met_first():
    # the follower lost its wall and curved about in free space (radius 50 mm, anticlockwise,
    # as the shipped follower does): the loop closes, but the wall was seen for 30 mm only
    level = ExploreLevel(GoalLevel(says(40, 0), Goal(0, 0)), says(30, -20, fired="6"))
    level.phase = Phase.OUTER
    fired = []
    for k in range(400):
        a = math.radians(k)  # one degree a tick
        pose = Pose(50.0 * math.sin(a), 50.0 - 50.0 * math.cos(a), a)
        seen = {0: 50.0} if k < 35 else {}
        fired.append(level.propose(percept(distances=seen, pose=pose, time=0.1 * k)).fired)
        if level.phase is not Phase.OUTER:
            break
    assert fired[-1] == "explore: wall lost"
    assert level.phase is Phase.SEEK and level.grid is None
    loop = level.loops[-1]
    assert loop["closed"] and loop["kind"] == "obstacle" and loop["contact_mm"] < 50
    assert not level._early_loops  # not an obstacle to be marked, nor a candidate outer wall


def _faint_circle(level: ExploreLevel, start_time: float) -> str:
    """Follow from the origin round a circle of 50 mm anticlockwise, one degree a tick, the
    wall in sight for the first 35 ticks only; the last label fired."""
    level.phase = Phase.OUTER  # (what seeking does when it meets a wall)
    level.follower.tracker = None
    fired = ""
    for k in range(400):
        a = math.radians(k)
        pose = Pose(50.0 * math.sin(a), 50.0 - 50.0 * math.cos(a), a)
        seen = {0: 50.0} if k < 35 else {}
        fired = level.propose(percept(distances=seen, pose=pose,
                                      time=start_time + 0.1 * k)).fired
        if level.phase is not Phase.OUTER:
            break
    return fired


def test_a_faint_loop_gone_round_the_same_way_twice_went_round_an_obstacle():
    # the e-puck in room 1200041 with noise circled a thin black pillar twelve times, the
    # pillar in sight for 35 mm of each 740 mm loop: each loop was "round nothing", and
    # the exploration took 443 s (coverage 0.87). Curving about in free space does not
    # come round the same way twice: the second such loop is an obstacle met first.
    level = ExploreLevel(GoalLevel(says(40, 0), Goal(0, 0)), says(30, -20, fired="6"))
    assert _faint_circle(level, 0.0) == "explore: wall lost"
    assert not level._early_loops
    assert _faint_circle(level, 100.0) == "explore: that was an obstacle"
    assert len(level._early_loops) == 1 and level.phase is Phase.SEEK
    told = level.recoveries[-1]
    assert "gone round again" in told["why"] and "barely see" in told["plan"]


def test_a_short_loop_the_outer_walls_way_round_is_a_pocket_not_the_room():
    # along walls all the way (in sight on the left) but clockwise round 250 mm: a pocket
    # between a wall jutting out and the outer wall, not the room
    level = ExploreLevel(GoalLevel(says(40, 0), Goal(0, 0)), says(30, 20, fired="4"))
    level.phase = Phase.OUTER
    fired = []
    for k in range(400):
        a = math.radians(k)
        pose = Pose(40.0 * math.sin(a), -40.0 + 40.0 * math.cos(a), -a)  # clockwise
        fired.append(level.propose(percept(distances={0: 45.0}, pose=pose,
                                           time=0.1 * k)).fired)
        if level.phase is not Phase.OUTER:
            break
    assert fired[-1] == "explore: wall lost"
    assert level.phase is Phase.SEEK and level.grid is None  # no sector array over it
    loop = level.loops[-1]
    assert loop["closed"] and loop["kind"] == "outer wall" and loop["length_mm"] < 300


def test_a_wall_still_in_sight_ahead_is_turned_past_before_the_follower_starts():
    # an e-puck sees a wall ahead at 65 mm, beyond `seek` (60) but within sight: started
    # there, the follower (which ignores it) curved left along it with the wall on the right
    # and circled in free space (room 25014); the robot turns on until its front is clear
    level = ExploreLevel(GoalLevel(says(40, 0), Goal(0, 0)), says(40, -30, fired="6"))
    met = level.propose(percept(distances={1: 67.0, 2: 55.0}, time=0.0))
    assert level.phase is Phase.OUTER and met.fired == "explore: wall on the left"
    still_ahead = level.propose(percept(distances={1: 67.0, 2: 65.0}, time=0.1))
    assert still_ahead.fired == "explore: wall on the left"
    assert still_ahead.command.v == 0 and still_ahead.command.phi > 0  # turning right
    clear = level.propose(percept(distances={0: 60.0, 1: 67.0}, time=0.2))
    assert clear.fired == "outer wall: 6"  # the follower drives from here
