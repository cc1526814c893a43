"""Exploration end to end on the twin: every shipped world, the JSON, the bounds."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from exmor.behaviours.explore.sectors import SectorState
from exmor.behaviours.explore.settings import ExploreSettings
from exmor.khepera.twin.rooms import generate_room
from exmor.session.experiment import Experiment, build_session
from exmor.session.options import ExploreOptions, Options, RobotOptions
from exmor.session.records import Outcome
from tests.conftest import ROOT, TEST_WORLDS, WORLDS

STOP = b"D,0,0"
SHIPPED = sorted(p.stem for p in WORLDS.glob("*.toml"))


def explore(world: str, *, ideal: bool = True, seed: int = 1, options: Options = Options(),
            max_time: float | None = None):
    path = TEST_WORLDS / f"{world}.toml" if (TEST_WORLDS / f"{world}.toml").exists() \
        else WORLDS / f"{world}.toml"
    session = build_session(Experiment(level="explore", world=path,
                                       ideal=ideal, seed=seed, options=options,
                                       max_time=max_time))
    try:
        return session.run(), session
    finally:
        session.close()


@pytest.mark.parametrize("world", SHIPPED)
def test_with_ideal_sensors_exploration_completes_in_every_shipped_world(world):
    result, session = explore(world)
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    assert report["complete"] and report["sectors"]["unmarked"] == 0
    assert report["coverage"] >= 0.9
    obstacles = report["obstacles"]
    assert obstacles["found"] == obstacles["total"], obstacles  # every obstacle found
    assert report["time"] == pytest.approx(result.sim_time, abs=0.5)
    assert report["loops"][0]["kind"] == "outer wall"
    assert session.link.robot.port.device.transcript[-1].command == STOP


def test_an_exploration_cut_short_says_how_much_the_map_truly_covers_and_a_complete_one_not():
    # A student sees "incomplete" beside a map that may look done; the twin knows.
    result, _ = explore("empty", max_time=20.0)
    coverage = result.extra["exploration"]["coverage"]
    assert result.outcome is Outcome.TIME_LIMIT and 0.3 < coverage < 0.95
    assert result.message == (f"the time limit of 20 s was reached; the map truly covers "
                              f"{coverage:.0%} of the free area")
    result, _ = explore("empty")
    assert result.message == "exploration complete: every sector is marked"


@pytest.mark.parametrize("per_sector, limit, says", [
    (1.0, 29.0, "1 s for each of the 29 sectors inside the outer wall: "
                "explore.time_per_sector"),
    (0.0, 20.0, "a larger room needs a longer explore.time_limit")])
def test_the_explorations_limit_grows_with_the_sectors_inside_the_outer_wall(per_sector, limit,
                                                                           says):
    # a room of 2 x 1.5 m (some 450 sectors) took up to 2,069 s, past the 1,200 s of
    # time_limit; once the outer wall is known the limit is at least time_per_sector for
    # each sector inside it. Figure 5's arena has 29 (the lap takes about 20 s, the whole
    # exploration 60 s)
    options = Options(explore=ExploreOptions(time_limit=20.0, time_per_sector=per_sector))
    result, session = explore("one_obstacle", options=options)
    report = result.extra["exploration"]
    assert not report["complete"] and report["time_limit"] == limit
    assert result.sim_time == pytest.approx(limit, abs=0.5)
    assert f"gave up after {limit:g} s (" in result.message and says in result.message
    assert session.link.robot.port.device.transcript[-1].command == STOP


def test_the_explorations_settings_refuse_a_negative_time_per_sector():
    with pytest.raises(ValueError, match="time_per_sector must be 0 or more"):
        ExploreSettings(time_per_sector=-1.0)


def test_the_papers_figure_5_world_is_explored_round_its_obstacle():
    # one_obstacle.toml is Figure 5's arena: one obstacle in the middle, the start in the
    # bottom left corner.
    result, _ = explore("one_obstacle")
    loops = result.extra["exploration"]["loops"]
    round_it = [loop for loop in loops if loop["kind"] == "obstacle" and loop.get("encloses")]
    assert round_it and round_it[0]["unreachable"] > 0  # what it encloses is unreachable
    sectors = result.extra["exploration"]["sectors"]
    assert sectors["obstacle"] + sectors["unreachable"] + sectors["free"] == sectors["total"]


def test_when_the_first_wall_met_is_an_obstacle_it_goes_round_it_then_finds_the_outer_wall():
    # The start faces the box: the first loop turns the obstacle's way, so the robot turns
    # away from it, seeks again and only builds the sectors from the outer wall's loop; the
    # box met first is still marked (an obstacle, its inside unreachable)
    result, session = explore("obstacle_first")
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    # ... and never circled again: the loop met first already marks it
    assert [loop["kind"] for loop in report["loops"]] == ["obstacle", "outer wall"]
    assert report["obstacles"]["found"] == 1 and report["coverage"] >= 0.9
    assert report["sectors"]["unmarked"] == 0
    grid = session.explore_level.grid
    inside = grid.sector_of(155.0, 0.0)  # the box's centre, in the start frame
    assert grid.state(inside) in (SectorState.UNREACHABLE, SectorState.OBSTACLE)
    assert session.link.robot.port.device.transcript[-1].command == STOP


def test_with_noise_it_still_ends_and_reports_what_it_did():
    result, _ = explore("several_obstacles", ideal=False, seed=3)
    report = result.extra["exploration"]
    assert result.outcome in (Outcome.EXPLORED, Outcome.STOPPED)
    for key in ("complete", "sectors", "time", "revisits", "coverage", "map_scores",
                "obstacles", "loops", "reason"):
        assert key in report
    assert isinstance(report["revisits"], int) and report["revisits"] >= 0
    assert 0 <= report["coverage"] <= 1


def test_with_noise_obstacles_beside_the_outer_walls_sectors_are_still_gone_round():
    # In a small room every sector lies within half a sector of one the outer wall's loop
    # crossed. Those sectors once explained every reading, so the obstacles were never
    # circled: the robot scraped along them target after target, giving six up (seed 1).
    result, _ = explore("several_obstacles", ideal=False, seed=1)
    report = result.extra["exploration"]
    assert report["complete"] and report["coverage"] >= 0.9
    assert report["targets_given_up"] == 0 and not report["recoveries"]
    circled = [loop for loop in report["loops"] if loop["kind"] == "obstacle"]
    assert any(loop.get("encloses") for loop in circled), report["loops"]
    assert report["obstacles"]["found"] >= 3


def test_exploration_gives_up_at_its_time_limit_with_the_reason():
    options = Options(explore=ExploreOptions(time_limit=10))
    result, session = explore("several_obstacles", options=options)
    report = result.extra["exploration"]
    assert result.outcome is Outcome.STOPPED and not report["complete"]
    assert "gave up after 10 s" in result.message and "follow the outer wall" in result.message
    assert "explore.time_limit" in result.message  # what to change for a larger room
    assert result.sim_time < 11
    assert session.link.robot.port.device.transcript[-1].command == STOP


def test_a_smaller_sector_size_makes_more_sectors():
    coarse, _ = explore("empty", options=Options(explore=ExploreOptions(sector=120)))
    fine, _ = explore("empty", options=Options(explore=ExploreOptions(sector=60)))
    assert fine.extra["exploration"]["sectors"]["total"] > \
        2 * coarse.extra["exploration"]["sectors"]["total"]
    assert fine.extra["exploration"]["complete"] and coarse.extra["exploration"]["complete"]


def test_exmor_run_level_explore_prints_the_exploration_in_its_json():
    out = subprocess.run([sys.executable, "-m", "exmor", "run", "--level", "explore",
                          "--world", str(WORLDS / "l_room.toml"), "--ideal", "--json"],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert result["outcome"] == "explored"
    exploration = result["exploration"]
    assert exploration["complete"] is True
    assert set(exploration["sectors"]) == {"unmarked", "free", "obstacle", "unreachable",
                                           "total"}
    assert exploration["time"] > 0 and exploration["revisits"] >= 0
    assert exploration["coverage"] >= 0.9 and exploration["map_scores"]["f1_tol"] > 0.5
    assert result["map"]["method"] == "elfes"  # exploring builds a map


def test_wall_following_on_its_own_goes_once_round_and_stops():
    session = build_session(Experiment(level="forward", world=WORLDS / "empty.toml",
                                       ideal=True, plugin_levels=("follow-wall",),
                                       max_time=300))
    try:
        result = session.run()
    finally:
        session.close()
    assert result.outcome is Outcome.LOOP_CLOSED, result.message
    assert "outer wall" in result.message
    loop = result.extra["follow_wall"]["loop"]
    assert loop["closed"] and loop["kind"] == "outer wall"
    assert 1200 < loop["length_mm"] < 1800  # once round the 600 x 450 box, not twice
    assert session.link.robot.port.device.transcript[-1].command == STOP


def test_wall_following_follows_with_the_forward_file_and_says_when_the_wall_was_lost():
    # The right-hand follower, given for the left-hand loop: it turns away from the wall on
    # its left, loses it, and the run ends stopped, not as a closed loop.
    session = build_session(Experiment(level="forward", world=WORLDS / "empty.toml",
                                       ideal=True, plugin_levels=("follow-wall",),
                                       forward_file=ROOT / "examples" / "rules" /
                                       "wall_follow_right.rules", max_time=300))
    try:
        result = session.run()
    finally:
        session.close()
    follow = next(lv for lv in session.levels if lv.name == "follow-wall")
    assert follow.wall_follower.name == "wall_follow_right.rules"
    assert result.outcome is Outcome.STOPPED and "lost" in result.message
    assert result.extra["follow_wall"]["loop"]["lost"]
    assert session.link.robot.port.device.transcript[-1].command == STOP


def test_a_circle_that_follows_the_outer_wall_is_cut_short_as_a_revisit():
    # generated room 500037 with noise: the outer wall is taken for an obstacle, and the
    # circle is ended once it has turned 225 degrees clockwise, not after a lap and a half
    # (found in Figure 5's arena with noise seed 1 until getting near steered at the
    # sighting, then in room 500006 until the straight way out of wall sectors kept off
    # obstacles' insides)
    session = build_session(Experiment(level="explore", world=generate_room(500037),
                                       ideal=False, seed=500037, max_time=None))
    try:
        result = session.run()
    finally:
        session.close()
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED
    cut = [loop for loop in report["loops"] if loop.get("cut_short")]
    assert cut and all(loop["kind"] == "outer wall" and loop["revisit"] for loop in cut)
    assert all(-300 < loop["turning_deg"] <= -225 for loop in cut)
    assert not any(loop["kind"] == "outer wall" and loop["overshot"] for loop in report["loops"])
    assert report["revisits"] >= len(cut)


@pytest.mark.parametrize("ideal", [True, False])
def test_a_pocket_behind_a_thin_wall_beside_the_start_is_inside_the_outer_walls_loop(ideal):
    # the robot passes its start going the other way round the thin wall's tip before it
    # has gone round the pocket; the loop closed there once (coverage 0.88 ideal, 0.86 noisy)
    result, _ = explore("pocket_behind_thin_wall", ideal=ideal)
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    outer = [loop for loop in report["loops"] if "sectors" in loop][0]  # built the sectors
    assert outer["kind"] == "outer wall" and outer["turning_deg"] < -360  # round the pocket
    assert report["coverage"] >= 0.9, report


def odometry_error(session) -> float:
    """How far the odometry's pose is from the twin's true one at the end, mm."""
    belief, true = session.odometry.pose, session.last.true_pose
    return math.hypot(belief.x - true.x, belief.y - true.y)


def test_a_vertex_beside_the_robot_costs_neither_the_odometry_nor_the_map():
    # room 9141 with noise: the follower met a vertex no cone sees; when the twin's body
    # stopped dead there it pushed while the odometry ran 880 mm straight on (coverage
    # 0.76; then the pushing watch took the odometry back). Now the body scrapes round it.
    result, session = explore("vertex_beside_the_robot", ideal=False, seed=9141)
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    assert report["coverage"] >= 0.9, report
    assert odometry_error(session) < 100


@pytest.mark.parametrize("world, seed, dither", [("black_box_corner", 9105, False),
                                                 ("labyrinth", 0, True)])
def test_the_goal_and_avoid_levels_taking_turns_at_a_corner_is_noticed_within_seconds(
        world, seed, dither):
    # room 9105 with noise: wedged at the box's black corner while the goal and avoid levels
    # took turns; noticed after 20 s, the odometry was 300 mm off (coverage 0.79). Since
    # getting near an obstacle steers at the sighting that corner is gone round and never
    # wedged into; in the labyrinth with noise seed 0 the levels still take turns once (at
    # 70 s), and that is noticed
    result, session = explore(world, ideal=False, seed=seed)
    report = result.extra["exploration"]
    assert result.outcome is Outcome.EXPLORED, result.message
    if dither:
        assert any("took turns" in r["why"] for r in report["recoveries"])
    assert report["coverage"] >= 0.9, report
    assert odometry_error(session) < 300


def test_an_obstacle_loop_the_odometry_puts_beyond_the_outer_wall_is_gone_round_once():
    # noise seed 0 (the default of `exmor run`): the loop round the box ran beyond the outer
    # wall's path on one side; its ring had a gap there, enclosed nothing, and the box was
    # gone round four times more (revisits 4, 202 s against 61-71 s for seeds 1-5)
    result, _ = explore("one_obstacle", ideal=False, seed=0)
    report = result.extra["exploration"]
    assert report["complete"] and report["coverage"] >= 0.9
    circled = [loop for loop in report["loops"] if loop["kind"] == "obstacle"]
    assert len(circled) == 1 and circled[0]["unreachable"] > 0, report["loops"]
    assert report["revisits"] <= 1 and report["time"] < 120


def test_getting_near_an_obstacle_steers_at_where_it_was_seen():
    # the e-puck, noise seed 1: the box's corner seen 17° to the right at 56 mm; driven
    # straight on, it was passed at about 50 mm, never within `approach`, and the follower
    # began with nothing beside it: three loops of 200 mm round nothing, 137 s in all
    options = Options(robot=RobotOptions(model="epuck"))
    result, _ = explore("one_obstacle", ideal=False, seed=1, options=options)
    report = result.extra["exploration"]
    assert report["complete"] and report["coverage"] >= 0.9
    circled = [loop for loop in report["loops"] if loop["kind"] == "obstacle"]
    assert circled and all(loop["encloses"] for loop in circled), report["loops"]
    assert not report["recoveries"] and report["time"] < 80
