"""The exploration's no-progress watch, and each phase's recovery when it fires."""

from __future__ import annotations

import math

import pytest

from exmor.behaviours import Goal, Pose
from exmor.behaviours.explore.level import ExploreLevel, Phase
from exmor.behaviours.explore.loop import LoopTracker
from exmor.behaviours.explore.progress import ProgressWatch
from exmor.behaviours.explore.sectors import SectorGrid, SectorState
from exmor.behaviours.levels import GoalLevel
from tests.behaviours.helpers import percept, says

FREE = (math.inf,) * 8


def test_staying_on_the_spot_for_the_window_is_stuck():
    watch = ProgressWatch(min_displacement=30.0, window=20.0)
    stuck = [watch.update(10.0 + (k % 3), 0.0, 0.0, 0.1 * k) for k in range(250)]
    assert not any(stuck[:200]) and stuck[205]
    assert "less than 30 mm" in watch.why


def test_turning_on_the_spot_more_than_a_revolution_is_stuck_long_before_the_window():
    watch = ProgressWatch(max_turn_deg=400.0)
    stuck = [watch.update(0.0, 0.0, math.radians(6.0 * k), 0.1 * k) for k in range(100)]
    first = stuck.index(True)
    assert 66 <= first <= 68  # 400 degrees at 60 degrees per second: 6.7 s
    assert "on the spot" in watch.why


def test_driving_on_is_never_stuck():
    watch = ProgressWatch()
    assert not any(watch.update(4.0 * k, 0.0, 0.0, 0.1 * k) for k in range(1000))


def test_wheels_that_turn_while_the_readings_stay_the_same_are_pushing():
    watch = ProgressWatch(blocked_travel=40.0, frozen_mm=2.0)
    against = (math.inf, math.inf, 20.0, 22.0, math.inf, math.inf, math.inf, math.inf)
    stuck = [watch.update(4.0 * k, 0.0, 0.0, 0.1 * k, against) for k in range(20)]
    assert not any(stuck[:10]) and stuck[11]  # 40 mm of odometry, nothing came nearer
    assert "pushes" in watch.why
    approaching = ProgressWatch()
    assert not any(approaching.update(4.0 * k, 0.0, 0.0, 0.1 * k,
                                      (math.inf, math.inf, 80.0 - 4 * k, 80.0 - 4 * k)
                                      + (math.inf,) * 4) for k in range(15))


def level_in(phase: Phase) -> ExploreLevel:
    level = ExploreLevel(GoalLevel(says(40, 0, fired="1"), Goal(0, 0)), says(0, 60, "spin"))
    level.grid = SectorGrid(-200.0, -200.0, 80.0, 6, 6)
    level.phase = phase
    return level


def spin(level: ExploreLevel, seconds: float, start: float = 0.0,
         distances: dict[int, float] | None = None) -> list[str]:
    """Feed a robot turning on the spot at 60°/s; the proposals' labels."""
    return [level.propose(percept(pose=Pose(0.0, 0.0, math.radians(6.0 * k)),
                                  time=start + 0.1 * k, distances=distances)).fired
            for k in range(int(seconds * 10))]


def test_seeking_that_turns_on_the_spot_follows_the_wall_that_is_there():
    level = level_in(Phase.SEEK)
    level.grid = None
    level._early_loops = [[(900.0, 900.0), (990.0, 900.0), (990.0, 990.0)]]  # met one first
    level._escaping, level._escape_heading = True, math.pi  # turning away from it
    fired = spin(level, 10.0, distances={0: 50.0, 5: 50.0})
    assert "explore: stuck seeking, follow the wall here" in fired
    assert 20 <= fired.count("explore: turn away") <= 40  # until it faces away, 4 s at most
    assert level.phase is Phase.OUTER
    assert level.recoveries[0]["phase"] == Phase.SEEK.value


def test_following_the_outer_wall_without_progress_turns_away_and_gives_up_at_last():
    level = level_in(Phase.OUTER)
    level.grid = None
    level.follower.begin(percept())
    fired = spin(level, 60.0)
    assert any("stuck following the wall, turn away" in f for f in fired)
    assert any("stuck following the wall, drive on" in f for f in fired)
    assert level.finished is not None and "could not be followed" in level.finished
    assert [r["phase"] for r in level.recoveries] == [Phase.OUTER.value] * 3


def test_a_circle_that_makes_no_progress_marks_what_it_followed_and_navigates_on():
    level = level_in(Phase.CIRCLE)
    level._circle_point = (60.0, 0.0)
    level.follower.begin(percept())
    fired = spin(level, 10.0)
    assert any("stuck circling" in f for f in fired)
    assert level.phase is Phase.NAVIGATE
    assert level.grid.state(level.grid.sector_of(60.0, 0.0)) is SectorState.OBSTACLE
    assert level.loops[-1]["stuck"] is True


def test_navigating_on_the_spot_gives_the_target_up_and_blocks_the_waypoint():
    level = level_in(Phase.NAVIGATE)
    level.grid.set_state((2, 2), SectorState.FREE)  # the robot's sector
    fired = spin(level, 10.0)
    assert "explore: no progress, target given up" in fired
    assert level.stalled >= 1 and level.recoveries[0]["phase"] == Phase.NAVIGATE.value


def closed_ccw_loop(radius: float, cx: float = 0.0, cy: float = 0.0) -> LoopTracker:
    """A loop gone round counter-clockwise (the obstacle's way) of the given radius."""
    tracker = LoopTracker((cx + radius, cy, math.pi / 2))
    for k in range(1, 361):
        a = math.radians(k)
        if tracker.update(cx + radius * math.cos(a), cy + radius * math.sin(a),
                          a + math.pi / 2):
            break
    assert tracker.closed and tracker.kind == "obstacle"
    return tracker


def overshot_ccw_loop(radius: float, cx: float = 0.0, cy: float = 0.0) -> LoopTracker:
    """Two turns counter-clockwise without coming back to the start (it is passed 5 mm
    off): closed as overshot, its way round told by its turning alone, as a lap of the
    room with circles in free space on the way may be."""
    tracker = LoopTracker((cx + radius, cy, math.pi / 2), close_radius=1.0, rejoin_length=0.0)
    ox, r = cx - 5.0, radius + 10.0
    for k in range(1, 800):
        a = math.radians(k)
        if tracker.update(ox + r * math.cos(a), cy + r * math.sin(a), a + math.pi / 2):
            break
    assert tracker.overshot and tracker.kind == "obstacle" and not tracker.round_its_inside
    return tracker


def after_three_loops(make) -> ExploreLevel:
    """Following the outer wall after three loops the obstacle's way, made by `make`."""
    level = level_in(Phase.OUTER)
    level.grid = None
    for radius, cx, cy in ((100.0, 0, 0), (300.0, 1000, 0), (150.0, 0, 1000)):
        loop = make(radius, cx, cy)
        level._early_trackers.append(loop)
        level._early_loops.append(loop.ring())
    return level


def test_after_four_loops_the_obstacles_way_the_longest_is_taken_for_the_outer_wall():
    level = after_three_loops(overshot_ccw_loop)
    level.follower.tracker = overshot_ccw_loop(120.0, 1000, 1000)
    level.propose(percept(pose=Pose(1120.0, 1000.0, math.pi / 2), time=100.0))
    assert level.phase is Phase.NAVIGATE and level.grid is not None
    assert level.grid.columns * level.grid.size >= 600  # built from the 300 mm loop
    assert "longest" in level.recoveries[-1]["plan"]


def test_loops_closed_round_counter_clockwise_rings_are_never_taken_for_the_room():
    # the e-puck in room 25014 went round one polygon again and again, and the longest of
    # those loops was taken for the room (coverage 0.43): now it seeks other walls, and
    # after four tries the exploration ends saying why
    level = after_three_loops(closed_ccw_loop)
    for k in range(5):
        level.phase = Phase.OUTER
        level.follower.tracker = closed_ccw_loop(120.0 + k, 1000, 1000)
        level.propose(percept(pose=Pose(1120.0 + k, 1000.0, math.pi / 2), time=100.0 + k))
        assert level.grid is None
        assert (level.phase is Phase.SEEK) == (k < 4), k
    assert level.phase is Phase.DONE and not level.complete
    assert "found no outer wall" in level.finished
    assert [r["plan"] for r in level.recoveries].count("give up") == 1


def test_a_loop_round_an_obstacle_gone_round_before_does_not_count_towards_the_four():
    # met again from a cul-de-sac, one obstacle gone round four times is one obstacle: the
    # robot seeks on (room 12053 with noise went round a small dark pillar twice, and the
    # longest of four loops, 614 mm, was taken for the room); only at eight loops in all
    # does it conclude that it found no outer wall (and, each loop closed round a
    # counter-clockwise ring, none is taken for it: it seeks another wall)
    level = level_in(Phase.OUTER)
    level.grid = None
    loops = [closed_ccw_loop(radius) for radius in (100.0, 105.0, 110.0, 115.0, 120.0,
                                                       125.0, 130.0, 135.0)]
    for k, loop in enumerate(loops):
        level.phase, level.follower.tracker = Phase.OUTER, loop  # following, this loop closed
        level.propose(percept(pose=Pose(loop.start[0], 0.0, math.pi / 2), time=1.0 * k))
        assert level.phase is Phase.SEEK and level.grid is None, k
        concluded = any("found no outer wall" in r["why"] for r in level.recoveries)
        assert concluded == (k == 7), k
    assert level.revisits == 7


def test_readings_that_only_jitter_with_the_sensor_noise_while_the_wheels_turn_are_pushing():
    # the twin's IR noise moves a reading by some 3 %, tick by tick, robot moving or not
    jitter = (0.6, -1.2, 1.0, -0.5, 1.2, -1.0)
    watch = ProgressWatch()
    stuck = [watch.update(4.0 * k, 0.0, 0.0, 0.1 * k,
                          (45.0 + jitter[k % 6], 66.0 - jitter[k % 6]) + (math.inf,) * 6,
                          (0, 1, 2, 3, 4, 5)) for k in range(30)]
    assert not any(stuck[:15]) and any(stuck[15:20])  # 60 mm of odometry, nothing nearer
    approaching = ProgressWatch()  # coming nearer by 4 mm a tick is no jitter
    assert not any(approaching.update(4.0 * k, 0.0, 0.0, 0.1 * k,
                                      (math.inf, 100.0 - 4 * k + jitter[k % 6])
                                      + (math.inf,) * 6, (0, 1, 2, 3, 4, 5))
                   for k in range(20))


def approaching_level() -> ExploreLevel:
    """A level that has just seen an unknown obstacle ahead and gets near it to circle it."""
    level = level_in(Phase.CIRCLE)
    level._circle_point = (60.0, 0.0)
    level.follower.tracker = None
    return level


def test_getting_near_an_obstacle_stops_when_it_is_alongside_on_the_left():
    level = approaching_level()
    fired = level.propose(percept(distances={0: 40.0, 1: 66.0})).fired
    assert "approach" not in fired and level.follower.tracker is not None  # circling starts


def test_getting_near_an_obstacle_that_only_a_side_sensor_sees_and_not_moving_is_pushing():
    # a small black obstacle touches the robot's front left between the cones: driving on,
    # the 45° sensor's reading stays as it was while the odometry runs
    level = approaching_level()
    fired = [level.propose(percept(pose=Pose(4.0 * k, 0.0, 0.0), time=0.1 * k,
                                   distances={1: 66.0, 5: 70.0})).fired for k in range(25)]
    assert fired[0] == "circle: approach the obstacle"
    assert any("stuck circling" in f for f in fired[14:18])  # after 60 mm, not 5 s (200 mm)
    assert level.recoveries[0]["phase"] == Phase.CIRCLE.value


def test_driving_straight_alongside_a_wall_met_by_chance_is_not_pushing():
    # rooms 2253 and 2237: seeking straight on, parallel to a wall on the left 43 mm off;
    # the 45° sensor reads it 64 mm off, as steadily as if the robot pushed, but the 90°
    # sensor beside it sees it nearer: a wall alongside, not something ahead
    from exmor.behaviours.explore.level import SIDES_AND_FRONT

    watch = ProgressWatch()
    alongside = (43.0, 64.0) + (math.inf,) * 6
    assert not any(watch.update(4.0 * k, 0.0, 0.0, 0.1 * k, alongside, SIDES_AND_FRONT)
                   for k in range(100))
    # the same 45° reading with nothing beside it at 90° is something ahead: pushing
    ahead = (math.inf, 64.0) + (math.inf,) * 6
    assert any(watch.update(400.0 + 4.0 * k, 0.0, 0.0, 10.0 + 0.1 * k, ahead, SIDES_AND_FRONT)
               for k in range(100))


def test_driving_straight_on_too_far_says_where_the_heading_was_last_changed():
    # a follower turns at a corner (to heading 0 at x = 100), then its heading stays exactly
    # as it is while the odometry runs on: it has pushed at x = 100 all the while
    watch = ProgressWatch()
    poses = [(4.0 * k, 0.0, math.radians(2.0 * (25 - k))) for k in range(26)]
    poses += [(100.0 + 4.0 * k, 0.0, 0.0) for k in range(1, 200)]
    fired = [watch.update(x, y, h, 0.1 * k, straight_limit=500.0)
             for k, (x, y, h) in enumerate(poses)]
    assert True in fired and "straight on" in watch.why
    assert watch.pushed_from == (100.0, 0.0)


def test_following_a_long_wall_with_the_heading_held_is_not_pushing():
    # room 220002 (1851 x 1544 mm), ideal sensors: the follower held its heading exactly
    # along a 1.85 m wall, the wall's distance drifting from 49 to 44.5 mm; counting the
    # odometry alone that was pushing, and the odometry was taken back 1.4 m
    watch = ProgressWatch()
    along = [(49.0 - 0.0032 * 4 * k, 69.0) + (math.inf,) * 6 for k in range(500)]
    fired = [watch.update(4.0 * k, 0.0, 0.0, 0.04 * k, r, straight_limit=1500.0)
             for k, r in enumerate(along)]
    assert not any(fired)
    # the same stretch with every reading as it was from x = 800 on: pushing since there
    frozen = along[:200] + [along[200]] * 500
    watch = ProgressWatch()
    fired = [watch.update(4.0 * k, 0.0, 0.0, 0.04 * k, r, straight_limit=1500.0)
             for k, r in enumerate(frozen)]
    assert True in fired and "straight on" in watch.why
    assert 4.0 * fired.index(True) == pytest.approx(800.0 + 1500.0, abs=8.0)
    assert watch.pushed_from == (800.0, 0.0)
    # with noisy sensors, a reading moving back and forth within the noise is none
    watch = ProgressWatch()
    jitter = [(45.0 + (1.0 if k % 2 else -1.0), 66.0) + (math.inf,) * 6 for k in range(500)]
    fired = [watch.update(4.0 * k, 0.0, 0.0, 0.04 * k, r, straight_limit=1500.0)
             for k, r in enumerate(jitter)]
    assert 4.0 * fired.index(True) == pytest.approx(1500.0, abs=8.0)


def test_frozen_readings_say_where_they_froze():
    watch = ProgressWatch(blocked_travel=40.0)
    against = (math.inf, math.inf, 20.0, 22.0) + (math.inf,) * 4
    nearer = [(math.inf, math.inf, 60.0 - 4 * k, 60.0 - 4 * k) + (math.inf,) * 4
              for k in range(10)]  # coming nearer until it touches at x = 40
    readings = nearer + [against] * 20
    fired = [watch.update(4.0 * k, 0.0, 0.0, 0.1 * k, r) for k, r in enumerate(readings)]
    assert True in fired and "pushes" in watch.why
    assert watch.pushed_from == (40.0, 0.0)


def test_a_recovery_from_pushing_takes_the_odometry_back_and_backs_off_first():
    level = approaching_level()
    fired = [level.propose(percept(pose=Pose(4.0 * k, 0.0, 0.0), time=0.1 * k,
                                   distances={1: 66.0, 5: 70.0})).fired for k in range(25)]
    stuck = next(k for k, f in enumerate(fired) if "stuck circling" in f)
    assert "back off" in fired[stuck]
    assert level.pose_correction == Pose(0.0, 0.0, 0.0)  # it never moved from the start
    assert level.recoveries[0]["odometry_back_mm"] >= 60


def test_navigating_on_the_spot_blocks_the_waypoint_only_where_a_sensor_sees_something():
    free = level_in(Phase.NAVIGATE)
    spin(free, 10.0)
    assert free.stalled >= 1
    assert "o" not in "".join(free.grid.picture().to_json()["rows"])  # nothing seen, no wall
    for seen, state in ((math.inf, SectorState.UNMARKED), (50.0, SectorState.OBSTACLE)):
        level = level_in(Phase.NAVIGATE)
        level._target, level._waypoints = (5, 2), [(3, 2), (4, 2), (5, 2)]
        level.watch.why = "stuck"
        level._recover(percept(distances={2: seen, 3: seen}))  # 50 mm ahead: inside (3, 2)
        assert level.grid.state((3, 2)) is state
        assert level.grid.state((5, 2)) is SectorState.UNREACHABLE  # the target given up


def test_a_wall_lost_again_and_again_is_left_for_another_and_at_last_the_exploration_ends():
    """Found with the e-puck on generated rooms: it met the same wall at the same place,
    lost it the same way (a black wall, a small obstacle it curved off), and sought it
    again, for 20 minutes. Here every wall met is lost after 300 mm of nothing seen, and
    seeking brings the robot back to where it met it (x = 0) each time."""
    level = level_in(Phase.SEEK)
    level.grid = None
    wall = {0: 30.0, 1: 30.0, 2: 30.0, 3: 30.0}  # ahead and on the left
    fired, t, x = [], 0.0, 0.0
    while level.finished is None and t < 600.0:
        seeing = level.phase is Phase.SEEK and not level._escaping
        fired.append(level.propose(percept(pose=Pose(x, 0.0, 0.0), time=t,
                                           distances=wall if seeing else None)).fired)
        t, x = t + 0.1, 0.0 if seeing else x + 10.0
    plans = [r["plan"] for r in level.recoveries]
    assert plans == ["turn away and seek another wall"] * 4 + ["give up"]
    assert fired.count("explore: wall lost again, seek another") == 4
    assert fired.count("explore: wall lost") == 2 * 5  # two lost walls before each try
    assert "no wall could be followed round" in level.finished and t < 300.0
    assert level.complete is False


def test_walls_lost_at_different_places_are_sought_on_until_six_in_a_row():
    level = level_in(Phase.SEEK)
    level.grid = None
    wall = {0: 30.0, 1: 30.0, 2: 30.0, 3: 30.0}
    t, x = 0.0, 0.0
    while not level.recoveries and t < 300.0:  # each wall met 300 mm beyond the last
        seeing = level.phase is Phase.SEEK and not level._escaping
        level.propose(percept(pose=Pose(x, 0.0, 0.0), time=t,
                              distances=wall if seeing else None))
        t, x = t + 0.1, x + 10.0
    assert sum(1 for loop in level.loops if loop["lost"]) == 6
    assert level.recoveries[0]["why"] == "lost the walls it followed 6 times in a row"
    assert level.recoveries[0]["plan"] == "turn away and seek another wall"
