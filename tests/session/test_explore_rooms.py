"""Exploration in generated rooms nobody tuned it for: it completes, and never livelocks."""

from __future__ import annotations

from pathlib import Path

import pytest

from exmor.khepera.twin.rooms import RoomSpec, generate_room
from exmor.session.experiment import Experiment, build_session
from exmor.session.options import Options, RobotOptions, SensorOptions
from exmor.session.records import Outcome

WORLDS = Path(__file__).resolve().parents[2] / "examples" / "worlds"

ROOMS = (0, 1, 2, 4, 5, 12, 20, 48, 4719, 6206, 7033, 8040, 11010)
"""A fixed set: 4 is the issue's livelock (turning away between an obstacle and a wall
for ever), 12 a wall jutting out of the outer wall, 20 a free region cut off by wall
sectors, 48 the same obstacle gone round again and again, 7033 a pocket between a
wall jutting out and the outer wall, once taken for the whole room (coverage 0.25), 6206
a corner of the outer wall its first loop cut across, circled 56 times as an obstacle,
8040 a 118 mm gap between a pillar and the wall where the avoid level turned the robot
left and right for 700 s and vetoed every recovery, 4719 a narrow room askew to the
sectors where the follower circled at the end of a thin wall (its loops along the outer
wall were taken for obstacles and the room inside given up: coverage 0.85), 11010 a body
the twin held on the end of a polygon's edge for 42 s (coverage 0.40)."""


FOUND_MISCALIBRATED = "darkness"
"""Rooms lit by daylight whose rule was found while every run read its IR with the darkness
profile (the default before `auto`): walls read nearer than they are. A robot whose
calibration does not match the room's light is real (docs/calibration.md), so those rooms
keep that profile and the situation that found their rule."""


def explore_room(seed: int, *, ideal: bool, model: str = "khepera1", profile: str = "auto"):
    """Room `seed` explored (noise seed = room seed): the session and its result."""
    options = Options(robot=RobotOptions(model=model), sensors=SensorOptions(profile=profile))
    session = build_session(Experiment(level="explore", world=generate_room(seed), ideal=ideal,
                                       seed=seed, max_time=None, options=options))
    try:
        return session, session.run()
    finally:
        session.close()


def explored_completely(seed: int, spec: RoomSpec, *, ideal: bool) -> dict:
    """The report of room `seed` drawn from `spec` (rooms of other sizes), explored
    completely with coverage of at least 0.9."""
    session = build_session(Experiment(level="explore", world=generate_room(seed, spec),
                                       ideal=ideal, seed=seed, max_time=None))
    try:
        result = session.run()
    finally:
        session.close()
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    assert report["coverage"] >= 0.9, report
    return report


@pytest.mark.parametrize("seed", ROOMS)
def test_with_ideal_sensors_every_room_is_explored_completely(seed):
    session, result = explore_room(seed, ideal=True)
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    assert report["coverage"] >= 0.9, report
    assert report["time"] < 600  # long before the 1200 s limit
    assert session.link.robot.port.device.transcript[-1].command == b"D,0,0"


def test_with_noise_a_follower_that_loses_its_wall_does_not_take_its_circles_for_the_room():
    # room 2056 (noise seed 2056): the first walls met were on the robot's right, the
    # left-hand follower curved about in free space, and after four such circles the
    # longest was taken for the outer wall (complete at 81 s, coverage 0.20)
    _, result = explore_room(2056, ideal=False)
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    assert report["coverage"] >= 0.9, report
    outer = [loop for loop in report["loops"] if "sectors" in loop][0]  # built the sectors
    assert outer["kind"] == "outer wall" and outer["contact_mm"] >= 0.5 * outer["length_mm"]


def test_a_loop_along_the_outer_wall_taken_for_an_obstacle_gives_up_nothing_inside_it():
    _, result = explore_room(4719, ideal=True)
    report = result.extra["exploration"]
    early = [loop for loop in report["loops"] if "sectors" not in loop]
    assert early and all(loop["kind"] == "obstacle" for loop in early)  # met "first"
    assert any(r["why"] == "a loop taken for an obstacle met first spans the room"
               for r in report["recoveries"])
    assert report["coverage"] >= 0.9, report


def test_a_target_behind_a_thin_wall_is_reached_round_its_tip():
    # room 12003 with noise: after the outer wall the robot stood among wall sectors below
    # a thin wall jutting out, and drove straight at the nearest free sector, which lay
    # behind it; target after target was given up there (40 of them, coverage 0.82). Now a
    # failed straight drive is not tried again, and a wrong step across wall sectors is
    # blocked: the way goes round the wall's tip. Since the straight way out keeps off the
    # insides of obstacles gone round, room 12003 never drives it; room 500004 (ideal) does.
    _, result = explore_room(12003, ideal=False)
    report = result.extra["exploration"]
    assert report["targets_given_up"] <= 2 and report["coverage"] >= 0.9, report
    _, result = explore_room(500004, ideal=True)
    report = result.extra["exploration"]
    plans = [r["plan"] for r in report["recoveries"]]
    assert any(p.startswith("no straight drive out") for p in plans), plans
    assert report["targets_given_up"] <= 2 and report["coverage"] >= 0.9, report


def test_steps_blocked_on_the_way_do_not_end_the_exploration_early():
    # room 8011 with noise: three steps blocked while the robot slid along a wall left the
    # last free region without a way in, and "every sector is marked" came at 108 s with
    # coverage 0.87. Blocked steps now get one more try at the end (test_explore_navigation),
    # and since a lap rejoins its first stretch within 4 % of its length the noisy run takes
    # another way and blocks none; since getting near an obstacle steers at the sighting
    # the ideal run blocks none either, and room 95062 (ideal) is where a step is blocked.
    for ideal in (False, True):
        _, result = explore_room(8011, ideal=ideal, profile=FOUND_MISCALIBRATED)
        report = result.extra["exploration"]
        assert report["complete"] and report["coverage"] >= 0.9, (ideal, report)
    _, result = explore_room(95062, ideal=True)
    report = result.extra["exploration"]
    assert any("step into the waypoint" in r["plan"] for r in report["recoveries"])
    assert report["complete"] and report["coverage"] >= 0.9, report


def test_a_lap_that_circled_in_free_space_on_the_way_is_still_the_outer_wall():
    # room 63049 with noise: where the follower lost the tips of thin walls jutting out of
    # the outer wall it circled in free space, so its laps of the room turned +400° and were
    # taken for obstacles met first, one after another, until the 1200 s limit (the map
    # complete all along); the area a lap encloses says clockwise
    _, result = explore_room(63049, ideal=False)
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    outer = [loop for loop in report["loops"] if "sectors" in loop][0]  # built the sectors
    assert outer["kind"] == "outer wall" and outer["turning_deg"] > 0
    assert report["time"] < 300 and report["coverage"] >= 0.9, report


def test_a_lap_that_loses_a_black_walls_tip_just_before_its_start_closes_there():
    # the e-puck in room 63017, ideal: each lap of the room lost the tip of a black wall
    # (its sensors see black only very near) 51-63 mm before its start; four laps in a row
    # were taken for a follower gone astray, and after seeking other walls the exploration
    # ended incomplete at 938 s with the map complete
    _, result = explore_room(63017, ideal=True, model="epuck")
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    outer = [loop for loop in report["loops"] if "sectors" in loop][0]  # built the sectors
    assert outer["closed"] and outer["kind"] == "outer wall"
    assert report["time"] < 400 and report["coverage"] >= 0.9, report


def test_a_black_walls_tip_rounded_out_of_sight_loses_no_lap():
    # the e-puck in room 800051, ideal: down one side of a black wall jutting into the
    # room, round its tip with nothing in sight for 323 mm and 242°, up the other side.
    # Lost at 300 mm, every lap ended at the tip, and after seeking four other walls the
    # exploration ended "no wall could be followed round" at 884 s with the map complete
    _, result = explore_room(800051, ideal=True, model="epuck")
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    assert not any(loop["lost"] for loop in report["loops"]), report["loops"]
    assert report["time"] < 300 and report["coverage"] >= 0.9, report


def test_a_thin_black_pillar_barely_seen_is_gone_round_once_or_twice_not_twelve_times():
    # the e-puck in room 1200041 with noise circled a thin black pillar, in sight for 35 mm
    # of each 740 mm loop; twelve loops were "round nothing" before it sought the outer
    # wall elsewhere (443 s, coverage 0.87)
    _, result = explore_room(1200041, ideal=False, model="epuck")
    report = result.extra["exploration"]
    faint = [loop for loop in report["loops"] if loop["closed"] and loop["contact_mm"] < 100]
    assert len(faint) == 2, report["loops"]
    assert any("barely see" in r["plan"] for r in report["recoveries"]), report["recoveries"]
    assert report["complete"] and report["coverage"] >= 0.9 and report["time"] < 300, report


def test_a_lap_beside_its_first_stretch_across_a_thin_wall_goes_on_round_the_room():
    # room 900045 with noise: down one side of a thin wall, round its tip, and 2.3 m later
    # down a passage beside it, 80 mm from where the lap had rounded the tip; "rejoined"
    # there at -20° of turning, its ring left a third of the room out ("complete" at
    # coverage 0.61 after 59 s)
    _, result = explore_room(900045, ideal=False)
    report = result.extra["exploration"]
    outer = [loop for loop in report["loops"] if "sectors" in loop][0]  # built the sectors
    assert outer["kind"] == "outer wall" and outer["turning_deg"] < -300, report["loops"]
    assert report["complete"] and report["coverage"] >= 0.9, report


def test_a_wall_in_sight_ahead_is_not_followed_with_it_on_the_right():
    # the e-puck in room 25014, ideal: it went round a polygon beside the wall (a passage
    # of 113 mm for its 70 mm body) nine times and never round the room, and the longest
    # of those counter-clockwise loops (603 mm) was taken for the outer wall: "complete"
    # at coverage 0.43; then it said honestly that it found no outer wall. The loops came
    # from its follower starting with a wall 60-67 mm ahead, beyond what the follower
    # reacts to: it curved left along that wall with it on the right. Now the robot turns
    # past it first (loops round one obstacle never taken for the room: test_progress.py)
    _, result = explore_room(25014, ideal=True, model="epuck")
    report = result.extra["exploration"]
    assert report["complete"] and report["coverage"] >= 0.9, report
    assert report["time"] < 200, report


@pytest.mark.parametrize("ideal", [True, False])
def test_a_follower_circling_beside_a_wall_turns_it_onto_its_left(ideal):
    # the e-puck in room 280036: past a black wall's tip the follower lost its wall and
    # curved left in a circle whose top lay 45-60 mm below the top wall; the wall was on
    # the robot's right there, and the avoid level turned it away each time it met that
    # wall ahead. Lap after lap lost there: "no wall could be followed round" at 980-1085 s
    session, result = explore_room(280036, ideal=ideal, model="epuck")
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    assert report["coverage"] >= 0.9 and report["time"] < 400, report
    # no lap given up for lost walls (a loop met first that ran along the outer wall may
    # be told so, since laps no longer rejoin their first stretch across a wall)
    assert not any("seek another wall" in r["plan"] for r in report["recoveries"]), \
        report["recoveries"]


def test_a_labyrinths_lap_along_both_sides_of_its_walls_is_told_by_its_turning():
    # the shipped labyrinth with noise seed 2: the lap runs along both sides of every wall
    # and its ring encloses next to nothing (240 mm² for 3.1 m), so the sign of that area
    # is noise; read as counter-clockwise, the lap was taken for an obstacle met first and
    # the exploration took 123 s instead of 71 s
    session = build_session(Experiment(level="explore", world=WORLDS / "labyrinth.toml",
                                       ideal=False, seed=2, max_time=None))
    try:
        result = session.run()
    finally:
        session.close()
    report = result.extra["exploration"]
    first = report["loops"][0]
    assert first["kind"] == "outer wall" and "sectors" in first, report["loops"]
    assert report["complete"] and report["time"] < 100, report


def test_laps_that_lost_a_black_walls_tip_give_up_nothing_inside_them():
    # room 96019, ideal: each lap of the room lost a black wall's tip just before its start
    # and circled in free space there (turning +20-35°), so the laps were taken for
    # obstacles met first; the longest was then taken for the room, and the insides of the
    # others, the whole room, became unreachable ("complete" at coverage 0.72). They were
    # told by the room's way round (that rule: test_explore_navigation.py); since a tip
    # rounded out of sight keeps its lap, the first lap of the room closes
    _, result = explore_room(96019, ideal=True, profile=FOUND_MISCALIBRATED)
    report = result.extra["exploration"]
    outer = [loop for loop in report["loops"] if "sectors" in loop][0]  # built the sectors
    assert outer["kind"] == "outer wall" and outer["closed"], report["loops"]
    assert report["complete"] and report["coverage"] >= 0.9, report


def test_a_robot_in_a_pocket_behind_a_thin_wall_goes_back_the_way_it_came():
    # room 81043, ideal: the outer wall's lap ran into the pocket between a black wall and
    # the arena's wall and out again round the black wall's tip. Every sector there was a
    # wall sector, so the planner drove straight at the free sectors beyond the black wall,
    # or stepped across its sectors: 46 targets given up in 600 s at that wall, the middle
    # of the room never seen (coverage 0.82). Once a straight drive failed, the robot goes
    # back along its own path, round the tip.
    _, result = explore_room(81043, ideal=True)
    report = result.extra["exploration"]
    assert report["complete"] and report["coverage"] >= 0.9, report
    assert report["targets_given_up"] <= 2 and report["time"] < 300, report


def test_an_epuck_between_a_black_pillar_and_the_wall_does_not_give_target_after_target_up():
    # the e-puck in room 25002 with noise: wedged between a black pillar it sees only very
    # near and the wall, it gave up 20 targets there one after another (200 s, coverage
    # 0.85). Walking along the wall after the third recovery at one place got it out; since
    # a wall in sight ahead is turned past before following, its run takes another course
    # and it is not wedged there at all (the walk's own tests: test_explore_navigation.py)
    _, result = explore_room(25002, ideal=False, model="epuck")
    report = result.extra["exploration"]
    assert report["complete"] and report["coverage"] >= 0.9, report
    assert report["targets_given_up"] <= 5, report


@pytest.mark.parametrize("seed, ideal", [(1, True), (3, False)])
def test_a_wall_longer_than_a_metre_and_a_half_is_followed_to_its_end(seed, ideal):
    # an empty 1800 x 600 mm room, larger than the generator's default rooms: the follower
    # drove straight along a long wall farther than 1.5 m and was taken for pushing into a
    # vertex, its odometry taken back to where its heading last changed, three times, and
    # the exploration ended (coverage 0.63 ideal, 0.71 with noise). Along a wall the
    # readings change; pushing, none does.
    spec = RoomSpec(width=(1800.0, 1800.0), height=(600.0, 600.0), obstacles=(0, 0))
    report = explored_completely(seed, spec, ideal=ideal)
    assert not [r for r in report["recoveries"] if "straight on" in r["why"]]


def test_a_wall_followed_at_one_distance_for_two_metres_is_no_vertex_pushed_into():
    # room 260011 of 1818 x 1887 mm, ideal: the follower held the first wall at a distance
    # whose readings did not change by a unit for 1.5 m, the length that was taken for
    # pushing into a vertex no sensor sees; the odometry was taken back 1.5 m and the
    # exploration was "complete" at coverage 0.34
    spec = RoomSpec(width=(1500.0, 2500.0), height=(1000.0, 2000.0), obstacles=(0, 8))
    report = explored_completely(260011, spec, ideal=True)
    assert not [r for r in report["recoveries"] if "straight on" in r["why"]]


def test_a_circle_that_went_round_the_room_again_gives_up_nothing_inside_it():
    # room 95056, ideal: a circle begun at a wall jutting out of the outer wall went round
    # the room along its outer wall, closed by its length after turning +212°, and was
    # taken for an obstacle: the room's inside, 20 sectors, was given up as its inside.
    # Since getting near an obstacle steers at the sighting, that circle goes round the
    # obstacle it set out for; `test_explore_navigation` keeps the rule itself.
    _, result = explore_room(95056, ideal=True)
    report = result.extra["exploration"]
    assert report["complete"] and report["coverage"] >= 0.9, report
    circles = [loop for loop in report["loops"][1:] if loop["length_mm"] > 2000]
    assert all(loop["revisit"] and not loop.get("unreachable") for loop in circles), \
        report["loops"]


@pytest.mark.parametrize("seed, ideal", [(210018, True), (210024, False)])
def test_a_room_smaller_than_a_pocket_is_explored_as_the_room(seed, ideal):
    # empty rooms of 332 x 255 and 304 x 280 mm: the lap along the walls (about 550 mm) is
    # shorter than any room's, and was taken for a pocket five times over, in five
    # directions; the exploration ended "no wall could be followed round" with its map
    # complete. Found again from another direction, the short loop is the room.
    spec = RoomSpec(width=(300.0, 500.0), height=(250.0, 400.0), obstacles=(0, 2))
    report = explored_completely(seed, spec, ideal=ideal)
    assert report["time"] < 100, report
    assert [r for r in report["recoveries"] if "small room" in r["plan"]]
