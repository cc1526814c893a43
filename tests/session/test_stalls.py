"""Stalls end to end on the twin: recorded in the result and the run log, and the goal
level's escape (issue 13: the robot pushing the triangle's vertex for a whole minute; since
the twin's body slides along what it touches it scrapes round the vertex after a while, but
the goal and avoid rules still take turns there first)."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from exmor.behaviours.percept import Goal
from exmor.khepera.twin.world_file import load_world
from exmor.session.experiment import Experiment, build_session, default_rules
from exmor.session.options import Options, OptionsError, parse_options
from exmor.session.replay import Recording
from exmor.commands.run import add_parser as add_run_parser
from tests.conftest import ROOT
from tests.session.behind_goals import goals_behind

WORLDS = ROOT / "examples" / "worlds"
SEVERAL = WORLDS / "several_obstacles.toml"
VERTEX_GOAL = Goal(330.0, -420.0)  # behind the triangle, as the issue reports it
SMOOTH = ROOT / "examples" / "rules" / "goal_smooth.rules"
LABYRINTH = WORLDS / "labyrinth.toml"
WALLED_GOAL = Goal(114.6, -305.5)  # behind the labyrinth's first wall, 57 mm from another


def options(escape: bool, profile: str = "auto") -> Options:
    o = Options()
    return o.replace(goal=o.goal.replace(escape=escape),
                     sensors=o.sensors.replace(profile=profile))


def run(goal: Goal, *, escape: bool, world=SEVERAL, seed: int = 0, max_time: float = 60.0,
        log: Path | None = None, rules: Path = SMOOTH, ideal: bool = False,
        profile: str = "auto"):
    """A goal run; `world` a file or a World made in code."""
    session = build_session(Experiment(level="goal", world=world, goal=goal, seed=seed,
                                       ideal=ideal, goal_file=rules,
                                       options=options(escape, profile),
                                       max_time=max_time, log_path=log))
    try:
        return session.run()
    finally:
        session.close()


def test_without_the_escape_the_vertex_dither_is_recorded_in_the_result_and_the_log(tmp_path):
    log = tmp_path / "run.csv"
    result = run(VERTEX_GOAL, escape=False, log=log)
    stalls = result.to_json()["stalls"]
    assert len(stalls) == 1
    stall = stalls[0]
    assert stall["kind"] == "dither" and stall["start"] < 5 and stall["duration"] > 10
    assert stall["where"] == "the triangle (obstacle[2])"
    assert {(x["level"], x["rule"]) for x in stall["levels"]} == {("avoid", "2"), ("goal", "2")}
    assert stall["text"].startswith("stuck at the triangle (obstacle[2]) for ")
    assert stall["true_pose"] is not None and stall["pose"] is not None
    assert "escapes" not in result.extra or result.extra["escapes"] == []
    # the run log: the JSON sidecar's result, and a column that says so while it lasts
    sidecar = json.loads(log.with_suffix(".json").read_text())
    assert sidecar["result"]["stalls"] == stalls
    rows = list(csv.DictReader(log.open()))
    stuck = [r for r in rows if r["stall"]]
    assert stuck and all(r["stall"].startswith("stuck at the triangle") for r in stuck)
    assert float(stuck[0]["time"]) == pytest.approx(stall["detected"], abs=0.2)
    assert not rows[0]["stall"]
    # and a replay reads it back
    replay = Recording.load(log)
    first = rows.index(stuck[0])
    assert replay.records[first].stall == stuck[0]["stall"]
    assert replay.records[0].stall is None


def test_with_the_escape_the_vertex_goal_is_reached_without_contact():
    result = run(VERTEX_GOAL, escape=True)
    assert result.outcome.value == "goal_reached", result.message
    assert result.collisions <= 3 and result.sim_time < 40
    escapes = result.extra["escapes"]
    assert escapes and escapes[0]["outcome"] == "left the outline"
    assert escapes[0]["rho_end"] < escapes[0]["rho_start"]


def test_a_goal_57_mm_from_a_wall_is_reached_by_the_last_approach():
    """Behind the labyrinth's first wall and beside another: the escape brings the robot
    round, the last approach past the avoid rules, which see the wall beyond the goal."""
    result = run(WALLED_GOAL, escape=True, world=LABYRINTH, rules=default_rules("goal.rules"),
                 max_time=120.0)
    assert result.outcome.value == "goal_reached", result.message
    assert result.collisions == 0


def test_the_escape_stays_off_while_exploring():
    session = build_session(Experiment(level="explore", world=WORLDS / "empty.toml",
                                       max_time=1.0))
    try:
        assert session.goal_level.escape is None
    finally:
        session.close()


def test_switching_the_escape_off_live_takes_effect_at_once():
    session = build_session(Experiment(level="goal", world=LABYRINTH, goal=WALLED_GOAL,
                                       max_time=60.0))
    try:
        assert session.goal_level.escape.enabled
        session.apply_options(options(False))
        assert not session.goal_level.escape.enabled
        result = session.run()
        assert result.outcome.value == "time_limit" and result.extra["escapes"] == []
        assert result.extra["stalls"]
    finally:
        session.close()


def test_goal_escape_in_the_options_file_must_be_true_or_false():
    assert parse_options("[goal]\nescape = false\n").goal.escape is False
    assert Options().goal.escape is True
    with pytest.raises(OptionsError) as caught:
        parse_options("[goal]\nescape = 1\n", "o.toml")
    assert "o.toml:2:10: goal.escape: expected true or false, got 1" in str(caught.value)


def test_exmor_run_no_escape_reports_the_stall_in_words():
    import argparse

    from exmor.commands.run import run_command

    parser = argparse.ArgumentParser()
    add_run_parser(parser.add_subparsers())
    args = parser.parse_args(["run", "--world", str(SEVERAL), "--goal", "330,-420",
                              "--goal-controller", str(SMOOTH), "--no-escape"])
    out, err = io.StringIO(), io.StringIO()
    assert run_command(args, out, err) == 0
    text = out.getvalue()
    assert "stall at 2.2 s: stuck at the triangle (obstacle[2]) for 12 s: goal rule 2 and " \
           "avoid rule 2 alternate" in text


def behind_goals():
    """(world, obstacle, goal) for every obstacle of every shipped world with room behind
    it, clear of everything by the robot's radius and 30 mm (the avoid rules' `near`: at
    the goal the avoid level does not fight the goal level)."""
    found = []
    for world_file in sorted(WORLDS.glob("*.toml")):
        world = load_world(world_file)
        for index, goal in goals_behind(world, margin=30.0):
            found.append((world_file, index, goal))
    return found


BEHIND = behind_goals()


def test_goals_are_found_behind_the_obstacles_of_the_shipped_worlds():
    worlds = {w.stem for w, _, _ in BEHIND}
    assert {"one_obstacle", "several_obstacles", "labyrinth"} <= worlds
    assert len(BEHIND) >= 7


@pytest.mark.parametrize("rules", [default_rules("goal.rules"), SMOOTH],
                         ids=["goal.rules", "goal_smooth.rules"])
def test_the_shipped_goal_rules_reach_goals_behind_the_obstacles(rules):
    """Each goal on seeds 1 and 2 (noise on): at most a few contacts on every run, the
    goal reached on both seeds for all but at most one goal, on one of them for every."""
    misses = []
    for world, index, goal in BEHIND:
        reached = 0
        for seed in (1, 2):
            result = run(goal, escape=True, world=world, seed=seed, max_time=120.0,
                         rules=rules)
            assert result.collisions <= 5, (world.stem, index, seed, result.collisions)
            reached += result.outcome.value == "goal_reached"
        assert reached >= 1, (world.stem, index, goal)
        if reached < 2:
            misses.append((world.stem, index))
    assert len(misses) <= 1, misses


def test_on_a_robot_a_stall_is_placed_by_its_odometry_position():
    from exmor.behaviours.command import MotionCommand
    from exmor.behaviours.percept import Pose
    from exmor.session.records import TickRecord
    from exmor.session.stalls import StallRecorder

    recorder = StallRecorder()  # no world, no true pose: a real robot
    started = []
    for tick in range(300):
        t = tick * 0.06
        record = TickRecord(tick, t, (0,) * 8, (40.0,) + (float("inf"),) * 7, (0,) * 8,
                            Pose(46.0, -166.0, 0.0), None, MotionCommand(0.0, 90.0), (5, -5),
                            "avoid", "10")
        if (stall := recorder.observe(record, None)) is not None:
            started.append(stall)
    assert len(started) == 1
    assert started[0].where == "x 46, y -166 mm (odometry)"
    assert started[0].true_pose is None
    data = recorder.finish(18.0)
    assert data[0]["text"].startswith("stuck at x 46, y -166 mm (odometry) for 18 s: avoid rule 10")


# -- stuck on one spot beside an obstacle, nothing in the goal's way -----------------------
# Found on generated rooms: near the goal (within the goal rules' `near`, 100 mm) the goal
# rules turn on the spot towards it and the avoid rules turn away from an obstacle beside
# the robot, nothing moves, and nothing stands in the goal's way, which alone used to start
# an escape. Room 21007: the goal lies along the box's side, 97 mm away; room 22058: past a
# triangle's vertex, 67 mm away (within `home`, where the goal rules were left to finish).

ON_THE_SPOT = [(21007, Goal(-150.0, -492.0)), (22058, Goal(85.0, -274.0))]


def room_run(seed: int, goal: Goal, *, escape: bool, max_time: float = 40.0,
             profile: str = "auto"):
    """The shipped goal rules in generated room `seed`, ideal sensors."""
    from exmor.khepera.twin.rooms import generate_room

    return run(goal, escape=escape, world=generate_room(seed), seed=seed, max_time=max_time,
               rules=default_rules("goal.rules"), ideal=True, profile=profile)


@pytest.mark.parametrize("seed, goal", ON_THE_SPOT, ids=["beside a box", "past a vertex"])
def test_a_robot_stuck_on_one_spot_near_the_goal_escapes_and_reaches_it(seed, goal):
    # both rooms are lit by daylight, and the robot read its IR with the darkness profile
    # (the default then): the obstacle beside it read nearer than it was, as with any
    # robot calibrated in another light. Calibrated for the room's (`auto`), it reaches
    # both goals too.
    assert room_run(seed, goal, escape=True, max_time=60).outcome.value == "goal_reached"
    stuck = room_run(seed, goal, escape=False, profile="darkness")
    assert stuck.outcome.value == "time_limit"
    assert any(s["kind"] == "dither" and s["duration"] > 20 for s in stuck.extra["stalls"])
    result = room_run(seed, goal, escape=True, profile="darkness")
    assert result.outcome.value == "goal_reached" and result.collisions == 0
    near = [e for e in result.extra["escapes"] if e["rho_start"] < 100]
    assert near and near[-1]["outcome"] == "left the outline"


def test_a_goal_in_a_pocket_is_reached():
    """Room 31014: the goal lies in the pocket between the arena's left wall and a wall
    hanging from its top. Going round with the wall on the left follows the top wall away
    from the goal, and round the room: the goal is reached without a contact all the
    same (tests/behaviours/test_stall.py checks that an escape which led away is followed
    by one the other way round)."""
    result = room_run(31014, Goal(-120.0, 323.0), escape=True, max_time=90)
    assert result.outcome.value == "goal_reached", result.message
    assert result.collisions == 0


def test_a_way_round_that_leads_far_from_the_goal_is_given_up():
    """Room 43016: the goal lies deep in a pocket 119 mm wide between the arena's wall and
    a thin wall. The first escape, round the thin wall's tip, curves past the pocket's
    mouth and follows the arena's wall away; it used to go round the whole room until the
    time limit. Now it is left 200 mm farther from the goal than where it began, and the
    goal rules, driving straight back, bring the robot into the pocket."""
    result = room_run(43016, Goal(59.0, -251.0), escape=True, max_time=60)
    assert result.outcome.value == "goal_reached", result.message
    first = result.extra["escapes"][0]
    assert first["outcome"] == "led away"
    assert 200 < first["rho_end"] - first["rho_start"] < 220
    assert result.collisions == 0
