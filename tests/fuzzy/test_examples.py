"""The shipped fuzzy controllers: each checks clean for its level, is written in canonical
form, and does on the twin what its header says."""

from __future__ import annotations

import math

import pytest

from exmor.behaviours.arbitration import Arbiter
from exmor.behaviours.controllers import FuzzyController
from exmor.behaviours.levels import AvoidLevel
from exmor.behaviours.percept import Goal
from exmor.fuzzy import format_fcl, load_fcl
from exmor.session.experiment import Experiment, build_session
from exmor.session.records import Outcome

from .golden import EXAMPLES, ROOT, WORLDS, declared_level

EXAMPLE_FILES = sorted(EXAMPLES.glob("*.fcl"))
NOTHING_SEEN = {f"ir{i}": math.inf for i in range(8)} | {"v": 0.0, "phi": 0.0}


def test_there_are_the_four_examples():
    assert {p.name for p in EXAMPLE_FILES} >= {"avoid.fcl", "avoid_two_inputs.fcl",
                                               "goal_approach.fcl", "wall_follow_left.fcl"}


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_every_example_checks_clean_for_its_level_and_is_canonical(path):
    level = declared_level(path)
    assert level is not None, f"{path.name} does not say its level"
    result = load_fcl(path, level=level)
    assert result.diagnostics == ()
    assert format_fcl(result.program) == path.read_text(encoding="utf-8")


@pytest.mark.parametrize("name", ["avoid.fcl", "avoid_two_inputs.fcl"])
def test_the_avoiders_are_silent_when_nothing_is_near_and_act_when_blocked(name):
    controller = FuzzyController.from_file(EXAMPLES / name, level="avoid")
    assert controller.decide(NOTHING_SEEN) is None
    blocked = controller.decide(NOTHING_SEEN | {"ir0": 20.0, "ir1": 20.0, "ir2": 20.0,
                                                "ir3": 20.0, "ir4": 20.0, "ir5": 20.0})
    assert blocked is not None and blocked.command.v == 0.0 and blocked.command.phi != 0.0
    left = controller.decide(NOTHING_SEEN | {"ir1": 35.0})
    assert left is not None and left.command.phi > 0  # something on the left: turn right


def run(session):
    try:
        return session.run()
    finally:
        session.close()


@pytest.mark.parametrize("world", sorted(WORLDS.glob("*.toml")), ids=lambda p: p.stem)
def test_the_shipped_fuzzy_avoider_keeps_every_shipped_world_collision_free(world):
    controller = FuzzyController.from_file(EXAMPLES / "avoid.fcl", level="avoid")
    session = build_session(Experiment(level="forward", world=world, max_time=120, seed=0))
    session.arbiter = Arbiter([AvoidLevel(controller), *session.levels[1:]])
    result = run(session)
    assert result.outcome is Outcome.TIME_LIMIT
    assert result.collisions == 0
    assert session.link.twin.collisions == 0
    assert result.path_length > 2000  # it explored rather than dithering in a corner


@pytest.mark.parametrize("goal", [Goal(300, 0), Goal(250, -300), Goal(100, -400),
                                  Goal(300, -200)], ids=str)
def test_the_fuzzy_goal_approach_reaches_the_goal(goal):
    session = build_session(Experiment(level="goal", goal=goal, seed=1))
    session.goal_level.controller = FuzzyController.from_file(EXAMPLES / "goal_approach.fcl",
                                                              level="goal")
    result = run(session)
    assert result.outcome is Outcome.GOAL_REACHED, result.message
    assert result.goal_error["distance"] <= 15
    assert result.collisions == 0


def test_the_fuzzy_wall_follower_keeps_a_wall_on_its_left():
    session = build_session(Experiment(level="forward", world=WORLDS / "empty.toml",
                                       max_time=120, seed=0,
                                       forward_file=EXAMPLES / "wall_follow_left.fcl"))
    forward = next(level for level in session.levels if level.name == "forward")
    assert isinstance(forward.controller, FuzzyController)
    left_wall_seen: list[bool] = []
    session.listeners.append(lambda record: left_wall_seen.append(record.distances[0] < 60))
    result = run(session)
    assert result.outcome is Outcome.TIME_LIMIT and result.collisions == 0
    assert sum(left_wall_seen) / len(left_wall_seen) > 0.8
    assert result.path_length > 3000
