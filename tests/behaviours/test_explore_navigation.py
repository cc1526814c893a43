"""The exploration's navigation on a hand-made sector grid: progress and giving up."""

from __future__ import annotations

import math

from exmor.behaviours import Goal, MotionCommand, Pose
from exmor.behaviours.explore.level import ExploreLevel, ExploreSettings, Phase
from exmor.behaviours.explore.loop import LoopTracker
from exmor.behaviours.explore.sectors import SectorGrid, SectorState
from exmor.behaviours.levels import GoalLevel
from tests.behaviours.helpers import percept, says, silent


def navigating(settings: ExploreSettings = ExploreSettings()) -> ExploreLevel:
    """A level past its outer wall: a 4 x 1 row of sectors, the robot in the first."""
    level = ExploreLevel(GoalLevel(says(40, 0, fired="1"), Goal(0, 0)), silent(),
                         settings=settings)
    level.grid = SectorGrid(0.0, 0.0, 80.0, 4, 1)
    level.phase = Phase.NAVIGATE
    return level


def drive(level: ExploreLevel, poses, start: float = 0.0, dt: float = 0.1):
    """Feed one percept per pose, dt apart; the proposals' fired labels."""
    return [level.propose(percept(pose=pose, time=start + k * dt)).fired
            for k, pose in enumerate(poses)]


def test_a_robot_that_gets_no_nearer_its_waypoint_gives_the_target_up_after_the_stall_time():
    level = navigating(ExploreSettings(stall_timeout=20.0))
    wedged = [Pose(40.0 - (k % 2), 40.0, 0.0) for k in range(216)]  # 21.6 s rocking in place
    fired = drive(level, wedged)
    first = fired.index("explore: no progress, target given up")
    assert 195 <= first <= 215  # after 20 s, not at once and not after the 60 s timeout
    assert level.stalled == 1 and level.given_up == 1
    assert level.grid.state((1, 0)) is SectorState.UNREACHABLE  # the waypoint it never got to


def test_a_target_given_up_gets_one_more_try_when_nothing_else_is_left():
    level = navigating(ExploreSettings(stall_timeout=20.0))
    wedged = [Pose(40.0 - (k % 2), 40.0, 0.0) for k in range(600)]  # 60 s rocking in place
    fired = drive(level, wedged)
    assert fired.count("explore: no progress, target given up") == 2  # once more, not again
    assert level.given_up == 2
    assert level.grid.state((1, 0)) is SectorState.UNREACHABLE
    assert level.finished is not None and "every sector is marked" in level.finished


def test_a_step_blocked_on_the_way_opens_again_when_nothing_else_is_left():
    # the robot got stuck stepping from its sector into the next one (a thin wall the
    # sectors do not show, it was thought); with no other way to the unmarked sectors left,
    # the step is a guess that gets one more try, as a target given up does, rather than
    # the end of the exploration with three sectors never seen
    level = navigating()
    level.grid.block_step((0, 0), (1, 0))
    drive(level, [Pose(40.0, 40.0, 0.0)])
    assert level.finished is None
    assert not level.grid.step_blocked((0, 0), (1, 0))
    assert (level.goal_level.goal.x, level.goal_level.goal.y) == level.grid.centre((1, 0))


def test_a_robot_that_keeps_getting_nearer_is_not_stalled():
    level = navigating(ExploreSettings(stall_timeout=5.0))
    slow = [Pose(40.0 + 0.8 * k, 40.0, 0.0) for k in range(200)]  # 8 mm/s: 30 mm in 3.75 s
    fired = drive(level, slow)
    assert not any("given up" in f for f in fired)
    assert level.stalled == 0
    assert level.grid.state((1, 0)) is level.grid.state((2, 0)) is SectorState.FREE


def overridden_every(ticks: int, k: int) -> MotionCommand:
    """The command applied on tick `k`: the goal level's, or the avoid level's turning
    away, taking turns every `ticks` ticks."""
    return MotionCommand(40.0, 0.0) if (k // ticks) % 2 == 0 else MotionCommand(20.0, 90.0)


def test_the_goal_and_avoid_levels_taking_turns_with_no_way_made_for_5_s_is_stuck():
    level = navigating()  # the goal level says (40, 0): drive straight to the waypoint
    fired = [level.propose(percept(pose=Pose(40.0 - (k % 2), 40.0, 0.0), time=0.1 * k,
                                   command=overridden_every(3, k))).fired
             for k in range(130)]
    stuck = next(k for k, f in enumerate(fired) if "back off" in f)
    assert 50 <= stuck <= 52  # after 5 s, not after the 20 s of the stall time
    assert not any("turn away" in f for f in fired)  # it only backs off
    assert all("took turns" in r["why"] for r in level.recoveries)
    first, second = level.recoveries[:2]
    assert first["plan"] == "back off, try on"  # the same target once more
    assert second["plan"] == "the target is given up" and second["time"] >= first["time"] + 5
    assert level.given_up == 1


def test_the_goal_and_avoid_levels_taking_turns_while_getting_nearer_is_not_stuck():
    level = navigating()
    fired = [level.propose(percept(pose=Pose(40.0 + 2.0 * k, 40.0, 0.0), time=0.1 * k,
                                   command=overridden_every(3, k))).fired
             for k in range(100)]  # 20 mm/s: 30 mm nearer in 1.5 s, before 8 turns each
    assert not any("back off" in f for f in fired)
    assert level.recoveries == []


def test_a_target_given_up_where_a_sensor_sees_something_beside_it_gets_no_second_try():
    level = navigating(ExploreSettings(stall_timeout=20.0))
    # facing away from the waypoint, the rear sensors see something 40 mm behind: in (1, 0)
    wedged = [percept(pose=Pose(40.0 - (k % 2), 40.0, math.pi), time=0.1 * k,
                      distances={6: 40.0, 7: 40.0}) for k in range(600)]
    fired = [level.propose(p).fired for p in wedged]
    assert fired.count("explore: no progress, target given up") == 1  # not tried again
    assert level.grid.state((1, 0)) is SectorState.UNREACHABLE
    assert level.finished is not None and "every sector is marked" in level.finished


def test_a_recovery_move_passes_the_avoid_level_only_while_its_way_is_clear():
    from exmor.behaviours.explore.recovery import move_is_clear
    inf = math.inf
    in_a_gap = (30.0, inf, inf, inf, inf, 30.0, inf, inf)  # near on both sides only
    assert move_is_clear(MotionCommand(-40.0, 0.0), in_a_gap)  # back out the way it came
    assert move_is_clear(MotionCommand(40.0, 0.0), in_a_gap)  # or on along the gap
    assert move_is_clear(MotionCommand(0.0, 60.0), (5.0,) * 8)  # turning in place: always
    wall_behind = in_a_gap[:6] + (20.0, inf)
    assert not move_is_clear(MotionCommand(-40.0, 0.0), wall_behind)
    wall_ahead_left = (inf, 40.0, inf, inf, inf, inf, inf, inf)
    assert not move_is_clear(MotionCommand(40.0, 0.0), wall_ahead_left)


def test_a_target_whose_centre_a_sensor_sees_occupied_is_marked_obstacle_at_once():
    # The sector beyond is a known obstacle, so what the front sensors see at the target's
    # centre is explained: no circle, and no driving at the target until the dither rule.
    level = navigating()
    level.grid.set_state((2, 0), SectorState.OBSTACLE)
    level.propose(percept(pose=Pose(40.0, 40.0, 0.0), time=0.0))
    assert level._target == (1, 0)
    fired = level.propose(percept(pose=Pose(40.0, 40.0, 0.0), time=0.1,
                                  distances={2: 57.0, 3: 57.0})).fired
    assert fired == "explore: target seen occupied"
    assert level.grid.state((1, 0)) is SectorState.OBSTACLE


def in_a_pocket(jump_failed: bool) -> ExploreLevel:
    """A robot at (360, 120) among wall sectors (columns 2-4), the unmarked region beyond
    them (columns 0-1); it came along y = 20 from the region's side and up to where it is."""
    level = ExploreLevel(GoalLevel(says(40, 0, fired="1"), Goal(0, 0)), silent())
    grid = level.grid = SectorGrid(0.0, 0.0, 80.0, 5, 3)
    grid.mark([(i, j) for i in (2, 3, 4) for j in (0, 1, 2)], SectorState.OBSTACLE)
    level.phase = Phase.NAVIGATE
    for x in range(200, 361, 2):
        level.trail.add(float(x), 20.0)
    for y in range(20, 121, 2):
        level.trail.add(360.0, float(y))
    if jump_failed:
        level._jumps_failed.add((3, 2))  # a straight drive out of wall sectors failed once
    return level


def test_among_wall_sectors_the_robot_first_drives_straight_to_the_nearest_free_one():
    level = in_a_pocket(jump_failed=False)
    level.propose(percept(pose=Pose(360.0, 120.0, math.pi), time=0.0))
    assert level._retrace == []
    assert (level.goal_level.goal.x, level.goal_level.goal.y) == level.grid.centre((1, 1))


def test_once_a_straight_drive_failed_the_robot_goes_back_the_way_it_came():
    level = in_a_pocket(jump_failed=True)
    level.propose(percept(pose=Pose(360.0, 120.0, math.pi), time=0.0))
    assert level._retrace, "no way back planned"
    assert level.goal_level.goal.x == 360.0 and level.goal_level.goal.y < 120.0  # down first
    back = [Pose(360.0, float(y), -math.pi / 2) for y in range(120, 19, -4)] + \
           [Pose(float(x), 20.0, math.pi) for x in range(360, 235, -4)]
    fired = [level.propose(percept(pose=pose, time=0.1 * (k + 1))).fired
             for k, pose in enumerate(back)]
    assert "explore: back along its path" in fired
    assert "way back: 1" in fired  # the window's rule line says what the goal level is for
    assert level._retrace == [] and level._target == (1, 0)  # into the region beside it
    level.propose(percept(pose=back[-1], time=0.1 * (len(back) + 1)))
    assert (level.goal_level.goal.x, level.goal_level.goal.y) == level.grid.centre((1, 0))


def test_stuck_at_one_place_target_after_target_the_robot_walks_along_the_wall_first():
    # the goal and avoid levels take turns at one spot whatever the target: after the
    # third recovery there the robot first goes along the wall (the wall follower; here a
    # silent one, so straight on) for 300 mm, then on to its target from there
    level = ExploreLevel(GoalLevel(says(40, 0, fired="1"), Goal(0, 0)), silent())
    level.grid = SectorGrid(0.0, 0.0, 80.0, 8, 2)  # targets (1, 0), then (0, 1)
    level.phase = Phase.NAVIGATE
    fired, k = [], 0
    while len(level.recoveries) < 3 and k < 600:
        fired.append(level.propose(percept(pose=Pose(40.0 - (k % 2), 40.0, 0.0), time=0.1 * k,
                                           command=overridden_every(3, k))).fired)
        k += 1
    plans = [r["plan"] for r in level.recoveries]
    assert plans[:2] == ["back off, try on", "the target is given up"]  # (1, 0)
    # the third recovery, for the next target: its own plan, and then the walk
    assert plans[2] == ("back off, try on; stuck here 3 times: first follow the wall on the "
                        "left for 300 mm")
    given_up = level.given_up
    walked = [level.propose(percept(pose=Pose(40.0 + 4.0 * n, 40.0, 0.0),
                                    time=0.1 * (k + n))).fired for n in range(100)]
    assert "explore: wall walk" in walked
    end = walked.index("explore: walked along the wall")
    assert 74 <= end <= 76  # 300 mm from where it was stuck, at 4 mm a tick
    assert level._walk is None and level.given_up == given_up  # the walk gave nothing up


def test_a_walk_along_the_wall_is_taken_once_from_one_place_and_four_times_at_most():
    level = navigating()
    here, there = Pose(40.0, 40.0, 0.0), Pose(200.0, 40.0, 0.0)

    def stuck(pose: Pose, *targets: tuple[int, int]) -> list[bool]:
        """A recovery at `pose` for each target in turn: whether each starts a walk."""
        answers = []
        for target in targets:
            level._target = target
            answers.append(level._stuck_here_again(pose))
        return answers

    a, b = (1, 0), (2, 0)
    assert stuck(here, a, a, a) == [False, False, False]  # one target's own recoveries
    assert stuck(here, b) == [True]  # the third in a row at one place, for two targets
    level._walked_from.append((here.x, here.y))
    assert not any(stuck(here, a, b, a, b, a, b))  # walked from here once already
    assert stuck(there, a, b, a) == [False, False, True]
    level._walked_from += [(1000.0, 0.0), (2000.0, 0.0), (3000.0, 0.0)]  # four walks made
    assert not any(stuck(Pose(5000.0, 0.0, 0.0), a, b, a, b, a, b))


def lose_a_circle(level: ExploreLevel, seen: tuple[float, float], start: float) -> str:
    """Start a circle for something seen at `seen` and lose it: the robot curves left
    (as a follower that sees no wall does) with nothing in sight for 400 mm."""
    level._start_circle(percept(pose=Pose(40.0, 40.0, 0.0), time=start,
                                distances={0: 40.0}), seen)
    fired = ""
    for k in range(1, 200):
        a = math.radians(0.5 * k)
        pose = Pose(40.0 + 200.0 * math.sin(a), 240.0 - 200.0 * math.cos(a), a)
        fired = level.propose(percept(pose=pose, time=start + 0.1 * k)).fired
        if level.phase is not Phase.CIRCLE:
            break
    return fired


def test_what_two_lost_circles_saw_is_explained_even_on_the_outer_walls_ring():
    # the e-puck in room 95010 with noise: the thing it set out to circle lay in a sector
    # of the outer wall's ring, well inside the ring's path, and the circle was lost 40
    # times in 650 s (the sector was marked obstacle after two, but a ring sector did not
    # explain a sighting inside the ring), until the time limit
    level = navigating()
    level._ring_sectors = {(2, 0)}
    level._outer_ring = [(-200.0, -200.0), (-200.0, 300.0), (600.0, 300.0), (600.0, -200.0)]
    seen = (200.0, 40.0)  # in sector (2, 0), 160 mm inside the ring's path
    assert level._unexplained(*seen)
    assert lose_a_circle(level, seen, 0.0) == "explore: obstacle lost"
    assert level._unexplained(*seen)  # once may be a fluke
    assert lose_a_circle(level, seen, 30.0) == "explore: obstacle lost"
    assert level.grid.state((2, 0)) is SectorState.OBSTACLE
    assert not level._unexplained(*seen)  # no third circle for it


def test_a_circle_along_most_of_the_outer_walls_loop_went_round_the_room_again():
    # room 95056, ideal (until getting near an obstacle steered at the sighting): a circle
    # begun at a wall jutting out of the outer wall went the room's way round, as long as
    # its loop and through its sectors alone; taken for an obstacle, the room's inside was
    # given up as that obstacle's (coverage 0.84)
    level = navigating()
    level.grid = SectorGrid(0.0, 0.0, 100.0, 5, 4)
    ring = [(50.0, 50.0), (450.0, 50.0), (450.0, 350.0), (50.0, 350.0), (50.0, 50.0)]
    level._outer_ring = ring
    lap = level.grid.sectors_on_path(ring)
    assert level._round_the_room_again(lap, 1400.0)  # the lap is 1,400 mm
    assert not level._round_the_room_again(lap, 1000.0)  # too short: not the whole lap
    inner = level.grid.sectors_on_path([(150.0, 150.0), (350.0, 150.0), (350.0, 250.0),
                                        (150.0, 250.0), (150.0, 150.0)])
    assert not level._round_the_room_again(inner, 1400.0)  # round an obstacle inside it


def test_the_straight_way_out_of_wall_sectors_never_crosses_an_obstacles_inside():
    # several_obstacles, noise seed 2: among wall sectors, the robot was sent straight to
    # the nearest passable sector, through the inside of the box and triangle gone round as
    # one (their gap too narrow); the goal and avoid levels took turns there for 11 s
    level = navigating()
    grid = level.grid = SectorGrid(0.0, 0.0, 80.0, 4, 5)
    grid.mark([(i, j) for i in range(4) for j in range(5)], SectorState.OBSTACLE)
    grid.set_state((2, 1), SectorState.UNREACHABLE)
    grid.set_state((3, 1), SectorState.UNMARKED)  # nearest, behind the inside
    grid.set_state((1, 4), SectorState.UNMARKED)  # farther, in the clear
    assert level._way_in((0, 1)) == (1, 4)
    grid.set_state((1, 4), SectorState.OBSTACLE)
    assert level._way_in((0, 1)) == (0, 1)  # no straight way: sector by sector from here


def lap(corners: list[tuple[float, float]], step: float = 5.0) -> list[tuple[float, float]]:
    """Points every `step` mm along the closed polyline through `corners`."""
    points = []
    for (ax, ay), (bx, by) in zip(corners, corners[1:] + corners[:1]):
        n = max(1, int(math.hypot(bx - ax, by - ay) / step))
        points += [(ax + (bx - ax) * k / n, ay + (by - ay) * k / n) for k in range(n)]
    return points


def test_a_loop_taken_for_an_obstacle_met_first_that_ran_the_rooms_way_gives_up_nothing():
    # room 96019, ideal (until a tip rounded out of sight kept its lap): laps of the room
    # lost a black wall's tip and circled in free space there (+20-35° a lap), so they were
    # taken for obstacles met first; the longest became the room, and the insides of the
    # others, the whole room, were given up ("complete" at coverage 0.72)
    room = [(0.0, 0.0), (0.0, 600.0), (800.0, 600.0), (800.0, 0.0)]  # clockwise
    tracker = LoopTracker((0.0, 0.0, math.pi / 2))
    for x, y in lap(room)[1:] + [(0.0, 0.0), (0.0, 5.0), (0.0, 10.0)]:
        if tracker.update(x, y, 0.0):
            break
    assert tracker.closed
    level = navigating()
    level._early_loops = [lap([(20.0, 20.0), (20.0, 560.0), (760.0, 560.0), (760.0, 20.0)]),
                          lap([(300.0, 200.0), (500.0, 200.0), (500.0, 400.0), (300.0, 400.0)])]
    level._build_grid(tracker, 60.0)
    told = [r for r in level.recoveries if r["why"] == "a loop taken for an obstacle met "
            "first runs the room's way round"]
    assert len(told) == 1 and "nothing inside it is given up" in told[0]["plan"]
    grid = level.grid
    assert grid.state(grid.sector_of(200.0, 300.0)) is not SectorState.UNREACHABLE
    # the counter-clockwise loop was an obstacle: its inside is given up
    assert grid.state(grid.sector_of(400.0, 300.0)) is SectorState.UNREACHABLE
