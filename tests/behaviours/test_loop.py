"""Knowing when a wall-following loop is closed, and what it went round."""

from __future__ import annotations

import math

import pytest

from exmor.behaviours.explore.loop import (OBSTACLE, OUTER_WALL, LoopTracker, encloses, inside_by,
                                           middle, runs_clockwise, same_path)


def drive_circle(tracker: LoopTracker, *, cx: float, cy: float, r: float, turns: float,
                 ccw: bool = True, steps_per_turn: int = 360, wall_seen: bool = True) -> int:
    """Drive the tracker round a circle; returns the ticks until it reported done."""
    sign = 1 if ccw else -1
    a0 = math.atan2(tracker.start[1] - cy, tracker.start[0] - cx)
    for k in range(1, int(turns * steps_per_turn) + 1):
        a = a0 + sign * 2 * math.pi * k / steps_per_turn
        x, y = cx + r * math.cos(a), cy + r * math.sin(a)
        heading = a + sign * math.pi / 2
        if tracker.update(x, y, heading, wall_seen=wall_seen):
            return k
    return -1


def test_going_once_round_an_obstacle_closes_counter_clockwise():
    tracker = LoopTracker((100.0, 0.0, math.pi / 2))
    ticks = drive_circle(tracker, cx=0, cy=0, r=100, turns=2)
    assert tracker.closed and not tracker.overshot and tracker.kind == OBSTACLE
    assert 330 <= ticks <= 360  # back within 40 mm of the start, not a second time round
    assert tracker.length == pytest.approx(2 * math.pi * 100 * ticks / 360, rel=0.01)
    assert math.degrees(tracker.turning) == pytest.approx(ticks, abs=1)


def test_going_round_the_inside_of_the_outer_wall_is_clockwise():
    tracker = LoopTracker((300.0, 0.0, -math.pi / 2))
    drive_circle(tracker, cx=0, cy=0, r=300, turns=2, ccw=False)
    assert tracker.closed and tracker.kind == OUTER_WALL and tracker.turning < 0


def test_a_start_passed_a_little_away_closes_the_loop_where_it_rejoins_its_first_stretch():
    tracker = LoopTracker((100.0, 0.0, math.pi / 2), close_radius=1.0)
    ticks = drive_circle(tracker, cx=-5, cy=0, r=110, turns=3)  # 5 mm outside the start
    assert tracker.closed and tracker.rejoined and not tracker.overshot
    assert 225 <= ticks <= 370  # once round, not one and a half
    ring = tracker.ring()
    assert ring[-1] != ring[-2]  # closed back onto the first stretch, no gap in its sectors


def spiral_out(tracker: LoopTracker, *, r0: float, growth: float, turns: float,
               ccw: bool = False) -> None:
    """Round and round from the start (r0 mm from the origin; clockwise, the outer wall's
    way, unless `ccw`), `growth` mm farther out each turn: a lap comes back beside its
    first stretch, not onto it."""
    sign = 1 if ccw else -1
    for k in range(1, int(turns * 360) + 1):
        a = sign * math.radians(k)
        r = r0 + growth * k / 360
        if tracker.update(r * math.cos(a), r * math.sin(a), a + sign * math.pi / 2):
            return


def test_beside_its_first_stretch_a_short_lap_is_not_back_but_a_long_one_is():
    # 70 mm off its first stretch: across a small room (a lap of 0.85 m, REJOIN_SHARE of
    # it is 34 mm), but the odometry's drift on a lap of 2.7 m (at most rejoin_radius, 80)
    small = LoopTracker((100.0, 0.0, -math.pi / 2))
    spiral_out(small, r0=100.0, growth=70.0, turns=3)
    assert small.closed and small.overshot and not small.rejoined
    large = LoopTracker((400.0, 0.0, -math.pi / 2))
    spiral_out(large, r0=400.0, growth=70.0, turns=3)
    assert large.closed and large.rejoined
    assert math.degrees(large.turning) > -400  # once round
    # round an obstacle (counter-clockwise) the first stretch is as near as before
    obstacle = LoopTracker((100.0, 0.0, math.pi / 2))
    spiral_out(obstacle, r0=100.0, growth=70.0, turns=3, ccw=True)
    assert obstacle.closed and obstacle.rejoined


def test_a_start_passed_too_far_away_still_ends_the_loop_as_overshot():
    tracker = LoopTracker((100.0, 0.0, math.pi / 2), close_radius=1.0, rejoin_length=0.0)
    ticks = drive_circle(tracker, cx=-5, cy=0, r=110, turns=3)  # 5 mm outside the start
    assert tracker.closed and tracker.overshot
    assert 715 <= ticks <= 725  # two turns: 720 degrees (a jut adds half a turn to a lap)


def test_the_other_side_of_a_thin_wall_is_not_the_first_stretch():
    # along a thin wall and back on its other side, 20 mm away, going the other way
    tracker = LoopTracker((0.0, 0.0, 0.0), close_radius=1.0, close_turn_deg=0.0)
    for k in range(1, 40):
        tracker.update(10.0 * k, 0.0, 0.0)
    for k in range(40, 0, -1):
        tracker.update(10.0 * k, 20.0, math.pi)
    assert not tracker.rejoined


def test_a_loop_that_never_comes_back_is_abandoned_at_its_length_bound():
    tracker = LoopTracker((0.0, 0.0, 0.0), max_length=500.0)
    done_at = None
    for k in range(1, 1000):
        if tracker.update(float(k), 0.0, 0.0):
            done_at = k
            break
    assert tracker.abandoned and not tracker.closed and done_at == 501


def test_curving_about_with_no_wall_in_sight_loses_the_wall():
    # left, as round a tip, but on: lost once it has turned 300° (5/6 of the circle)
    tracker = LoopTracker((100.0, 0.0, math.pi / 2), lost_after=300.0)
    drive_circle(tracker, cx=0, cy=0, r=100, turns=2, wall_seen=False)
    assert tracker.lost and not tracker.closed
    assert tracker.length == pytest.approx(2 * math.pi * 100 * 300 / 360, abs=3)


@pytest.mark.parametrize("how", ["straight on", "turning right", "a wide left curve"])
def test_going_astray_with_no_wall_in_sight_loses_the_wall_after_300_mm(how):
    # a right-hand follower given for the left-hand loop turns away from the wall, and a
    # follower gone astray drives on: neither rounds a tip
    tracker = LoopTracker((0.0, 0.0, 0.0), lost_after=300.0)
    radius = {"straight on": math.inf, "turning right": -80.0, "a wide left curve": 400.0}[how]
    x = y = heading = 0.0
    for k in range(1, 2000):
        if math.isfinite(radius):
            heading = k / radius
            x, y = radius * math.sin(heading), radius * (1 - math.cos(heading))
        else:
            x = float(k)
        if tracker.update(x, y, heading, wall_seen=False):
            break
    assert tracker.lost and tracker.length == pytest.approx(301, abs=1)


def test_rounding_a_thin_walls_tip_unseen_keeps_the_loop():
    # the e-puck in room 800051 (ideal): down one side of a black wall, 323 mm and 242°
    # round its tip with the wall out of sight, up the other side. Lost at 300 mm, every lap
    # ended there and the exploration gave up at 884 s; now it is one loop.
    tracker = LoopTracker((0.0, 0.0, -math.pi / 2))
    for k in range(1, 301):  # 300 mm down the wall's left side, heading -y, wall on the left
        assert not tracker.update(0.0, -float(k), -math.pi / 2)
    r = 77.0
    for k in range(1, 241):  # 240° left round the tip, centre 77 mm to the left
        a = math.pi + math.radians(k)
        x, y = 77.0 + r * math.cos(a), -300.0 + r * math.sin(a)
        assert not tracker.update(x, y, a + math.pi / 2, wall_seen=False)
    assert tracker._unseen > tracker.lost_after
    assert not tracker.update(x, y + 1.0, math.pi / 2)  # the other side in sight
    assert not tracker.lost and not tracker.done


def test_a_tip_never_seen_again_is_lost_at_twice_the_distance():
    tracker = LoopTracker((0.0, 0.0, 0.0), lost_after=300.0)
    drive_circle(tracker, cx=0, cy=150, r=150, turns=1, wall_seen=False)  # 0.38°/mm left
    assert tracker.lost and tracker.length == pytest.approx(601, abs=2)


def test_a_short_back_and_forth_near_the_start_is_not_a_loop():
    tracker = LoopTracker((0.0, 0.0, 0.0))
    for x in (10, 20, 30, 20, 10, 0, 10, 20):
        tracker.update(float(x), 0.0, 0.0)
    assert not tracker.done and not tracker.left_start


def test_encloses_tells_inside_from_outside():
    square = [(0, 0), (100, 0), (100, 100), (0, 100)]
    assert encloses(square, 50, 50)
    assert not encloses(square, 150, 50)
    assert not encloses(square, -1, 99)
    circle = [(math.cos(a / 50 * math.tau) * 80, math.sin(a / 50 * math.tau) * 80)
              for a in range(50)]
    assert encloses(circle, 0, 0) and not encloses(circle, 0, 85)


def test_a_u_turn_back_past_the_start_is_not_a_loop():
    # out 150 mm along +x, half a turn on the spot, back past the start and on: a follower
    # of the other side does this; it never went round anything
    tracker = LoopTracker((0.0, 0.0, 0.0))
    for k in range(1, 151):
        tracker.update(float(k), 0.0, 0.0)
    for k in range(1, 181):
        tracker.update(150.0, 0.0, math.radians(k))
    for k in range(1, 301):
        assert not tracker.update(150.0 - k, 0.0, math.pi), k
    assert not tracker.closed and abs(math.degrees(tracker.turning)) == pytest.approx(180)


def _drive(tracker: LoopTracker, pose: list[float], *, turn_deg: float = 0.0,
           ahead: float = 0.0) -> bool:
    """Turn on the spot by `turn_deg`, then drive `ahead` mm straight, 1 mm or 1° a tick;
    True once the tracker reported done."""
    for _ in range(int(abs(turn_deg))):
        pose[2] += math.copysign(math.radians(1), turn_deg)
        if tracker.update(*pose):
            return True
    for _ in range(int(ahead)):
        pose[0] += math.cos(pose[2])
        pose[1] += math.sin(pose[2])
        if tracker.update(*pose):
            return True
    return False


def test_passing_the_start_the_other_way_round_a_thin_walls_tip_is_not_the_loops_end():
    # the start lies at the mouth of a pocket behind a thin wall (x = 0 .. -40, from y = 80
    # up): round the room clockwise, down the wall's near side and round its tip, the robot
    # passes its start going east, having left it going west; the loop ends only when it
    # has been round the pocket too and comes by going west again
    pose = [0.0, 0.0, math.pi + 0.9]  # started while turning the wall onto its left
    tracker = LoopTracker(tuple(pose))
    for turn, ahead in ((-51.6, 400), (-90, 400), (-90, 325), (-90, 380), (90, 0)):
        assert not _drive(tracker, pose, turn_deg=turn, ahead=ahead)
    assert math.degrees(tracker.turning) == pytest.approx(-231.6, abs=1)
    assert not _drive(tracker, pose, ahead=175)  # east past the start, 20 mm from it
    for turn, ahead in ((90, 380), (-90, 40), (-90, 400)):
        assert not _drive(tracker, pose, turn_deg=turn, ahead=ahead)
    assert _drive(tracker, pose, turn_deg=-90, ahead=400)  # west past the start: closed
    assert tracker.closed and math.degrees(tracker.turning) == pytest.approx(-411.6, abs=1)


def test_inside_by_needs_the_point_inside_and_clear_of_every_edge():
    # What the outer wall's path encloses by more than the margin cannot be that wall.
    square = [(0, 0), (100, 0), (100, 100), (0, 100)]
    assert inside_by(square, 50, 50, 20)
    assert not inside_by(square, 50, 15, 20)  # inside, but near the bottom edge
    assert not inside_by(square, 85, 85, 20)  # near a corner
    assert not inside_by(square, 150, 50, 20)  # outside
    assert inside_by(square, 50, 15, 10)


def test_a_twisted_lap_closes_back_at_its_start_going_its_way():
    # round the room clockwise (-360°), with a whole turn the other way on the way (+360°:
    # round an obstacle close beside the wall, room 4730): no net turning, and before the
    # fix the lap never closed and the robot went round and round until the 20 m bound
    pose = [0.0, 0.0, 0.0]
    tracker = LoopTracker(tuple(pose))
    for turn, ahead in ((0, 800), (-90, 400), (-90, 400), (360, 0), (0, 400), (-90, 400)):
        assert not _drive(tracker, pose, turn_deg=turn, ahead=ahead)
    assert _drive(tracker, pose, turn_deg=-90, ahead=100)  # at the start, turning east
    assert tracker.closed and not tracker.overshot and not tracker.abandoned
    assert abs(math.degrees(tracker.turning)) < 225 and tracker.length > 2300


def test_a_short_twisted_path_back_at_its_start_is_not_a_loop():
    # the same shape 4 times smaller (600 mm): below untwisted_length, so the turning still
    # has to say it went round something
    pose = [0.0, 0.0, 0.0]
    tracker = LoopTracker(tuple(pose))
    for turn, ahead in ((0, 200), (-90, 100), (-90, 100), (360, 0), (0, 100), (-90, 100),
                        (-90, 100)):
        assert not _drive(tracker, pose, turn_deg=turn, ahead=ahead)
    assert not tracker.closed


def _circle_left(tracker: LoopTracker, pose: list[float], radius: float) -> bool:
    """Drive once round a circle of `radius` mm counter-clockwise, 1° a tick, back to the
    same pose (a follower curving about in free space); True once the tracker was done."""
    step = radius * math.radians(1)
    for _ in range(360):
        pose[2] += math.radians(0.5)
        pose[0] += step * math.cos(pose[2])
        pose[1] += step * math.sin(pose[2])
        pose[2] += math.radians(0.5)
        if tracker.update(*pose):
            return True
    return False


def test_a_lap_with_circles_in_free_space_on_the_way_is_still_the_outer_wall():
    # round a 1000 x 400 room clockwise (-360°), with two whole circles to the left where
    # the follower lost a thin wall's tip (+720°): the turning says counter-clockwise, but
    # the ring encloses the room, and a small circle only its own small area (room 63049
    # with noise: such laps were taken for obstacles until the time limit)
    pose = [0.0, 0.0, 0.0]
    tracker = LoopTracker(tuple(pose))
    assert not _drive(tracker, pose, ahead=700)
    assert not _circle_left(tracker, pose, 40.0)
    for turn, ahead in ((0, 300), (-90, 400), (-90, 500)):
        assert not _drive(tracker, pose, turn_deg=turn, ahead=ahead)
    assert not _circle_left(tracker, pose, 40.0)
    for turn, ahead in ((0, 500), (-90, 400)):
        assert not _drive(tracker, pose, turn_deg=turn, ahead=ahead)
    assert _drive(tracker, pose, turn_deg=-90, ahead=100)  # at the start, turning east
    assert tracker.closed and not tracker.overshot
    assert math.degrees(tracker.turning) > 300  # two circles more than a lap
    assert tracker.kind == OUTER_WALL



def _lap_lost_at_the_end(offset: float) -> LoopTracker:
    """Clockwise round a 1000 x 400 room with the wall in sight, back up its west side
    `offset` mm west of the start with the wall out of sight for the last 300 mm (a black
    wall's tip the sensors miss, just before the start)."""
    tracker = LoopTracker((0.0, 0.0, 0.0))
    x = y = 0.0
    legs = ((1, 0, 1000), (0, -1, 400), (-1, 0, 1000 + offset), (0, 1, 450))
    for dx, dy, length in legs:
        heading = math.atan2(dy, dx)
        for _ in range(int(length)):
            x, y = x + dx, y + dy
            if tracker.update(x, y, heading, wall_seen=not (dy > 0 and y > -300)):
                return tracker
    return tracker


def test_a_lap_that_loses_its_wall_just_before_its_start_closes_there():
    # the e-puck in room 63017: each lap of the room lost the black wall's tip 51-63 mm
    # from where it began, was taken for a follower gone astray, and after four new tries
    # the exploration ended incomplete with the map complete
    tracker = _lap_lost_at_the_end(60.0)
    assert tracker.closed and not tracker.lost
    assert tracker.kind == OUTER_WALL


def test_a_lap_that_loses_its_wall_farther_from_its_start_is_lost():
    tracker = _lap_lost_at_the_end(150.0)
    assert tracker.lost and not tracker.closed


def test_only_a_loop_closed_round_a_counter_clockwise_ring_surely_went_round_an_obstacle():
    round_it = LoopTracker((100.0, 0.0, math.pi / 2))
    drive_circle(round_it, cx=0, cy=0, r=100, turns=2)
    assert round_it.closed and round_it.round_its_inside

    room = LoopTracker((300.0, 0.0, -math.pi / 2))
    drive_circle(room, cx=0, cy=0, r=300, turns=2, ccw=False)
    assert room.closed and not room.round_its_inside

    # two turns without coming back: its turning says obstacle, but it has no ring to
    # be sure by (a lap with circles in free space may turn so, room 4719)
    overshot = LoopTracker((100.0, 0.0, math.pi / 2), close_radius=1.0, rejoin_length=0.0)
    drive_circle(overshot, cx=-5, cy=0, r=110, turns=3)
    assert overshot.overshot and overshot.kind == OBSTACLE and not overshot.round_its_inside


def test_runs_clockwise_needs_a_ring_that_encloses_something():
    square = [(0.0, 0.0), (0.0, 400.0), (400.0, 400.0), (400.0, 0.0)]  # clockwise
    assert runs_clockwise(square) and not runs_clockwise(square[::-1])
    # along both sides of a wall and back: clockwise, but enclosing next to nothing
    sliver = [(0.0, 0.0), (0.0, 2.0), (1000.0, 2.0), (1000.0, 0.0)]
    assert not runs_clockwise(sliver)


def pinched_ring(dx: float = 0.0, dy: float = 0.0) -> list[tuple[float, float]]:
    """Two lobes joined by a narrow neck (a lap along a small room's walls that pinches in
    round an obstacle), every 5 mm, shifted by (dx, dy)."""
    corners = [(0, 0), (80, 0), (80, 30), (120, 30), (120, 0), (200, 0), (200, 150),
               (120, 150), (120, 40), (80, 40), (80, 150), (0, 150)]
    points = []
    for (ax, ay), (bx, by) in zip(corners, corners[1:] + corners[:1]):
        steps = max(1, int(math.dist((ax, ay), (bx, by)) // 5))
        points += [(ax + (bx - ax) * k / steps + dx, ay + (by - ay) * k / steps + dy)
                   for k in range(steps)]
    return points


def test_the_same_walls_followed_again_are_the_same_path_even_round_a_pinch():
    ring, again = pinched_ring(), pinched_ring(12.0, -9.0)
    assert not encloses(ring, *middle(again))  # its middle lies outside it, in the neck
    assert same_path(again, ring, within=40.0, share=0.8)


def test_a_path_along_other_walls_is_not_the_same_path():
    ring = pinched_ring()
    assert not same_path(pinched_ring(150.0, 0.0), ring, within=40.0, share=0.8)
    half = [p for p in ring if p[0] <= 100]  # the other one along one lobe only
    assert not same_path(half, ring, within=40.0, share=0.8)
    assert not same_path([], ring, within=40.0, share=0.8)


def test_a_lap_does_not_rejoin_its_first_stretch_across_it():
    # the Khepera I in room 900045 with noise: down one side of a thin wall, round its tip,
    # and 2.3 m later down a passage beside it, 80 mm from where the first stretch rounded
    # the tip and within 60° of its heading there, though the nearest of its points was
    # driven at 91° to it: closed there, the lap left a third of the room out of its ring
    tracker = LoopTracker((0.0, 0.0, -math.pi / 2))
    legs = [((0, 0), (0, -150)), ((0, -150), (50, -200)), ((50, -200), (1000, -200)),
            ((1000, -200), (1000, 300)), ((1000, 300), (110, 300)), ((110, 300), (110, -260))]
    for (ax, ay), (bx, by) in legs:
        heading = math.atan2(by - ay, bx - ax)
        n = int(math.hypot(bx - ax, by - ay))
        for k in range(1, n + 1):
            if tracker.update(ax + (bx - ax) * k / n, ay + (by - ay) * k / n, heading):
                break
    # past the diagonal (60 mm off, 45° off its heading), nearest the stretch going east
    assert not tracker.done, (tracker.length, tracker._joined_at)


def test_a_loop_round_nothing_back_at_its_start_unseen_does_not_close():
    # 500 mm round a rectangle with no wall in sight, turning left 270° in all: rounding a
    # tip as far as the lost rule knows, but back at its start it went round nothing, and
    # closed there it would be taken for a loop round an obstacle
    tracker = LoopTracker((0.0, 0.0, 0.0))
    legs = [((0, 0), (150, 0)), ((150, 0), (150, 100)), ((150, 100), (0, 100)),
            ((0, 100), (5, 0))]
    for (ax, ay), (bx, by) in legs:
        heading = math.atan2(by - ay, bx - ax)
        n = int(math.hypot(bx - ax, by - ay))
        for k in range(1, n + 1):
            tracker.update(ax + (bx - ax) * k / n, ay + (by - ay) * k / n, heading,
                           wall_seen=False)
    assert tracker._rounding_a_tip() and tracker._unseen > tracker.lost_after
    assert not tracker.closed and not tracker.done
