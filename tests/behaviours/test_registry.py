"""Levels and controllers by name, with real entry points from a temporary distribution."""

from __future__ import annotations

import textwrap
import uuid

import pytest

from exmor.behaviours import (ENTRY_POINT_CONTROLLERS, ENTRY_POINT_LEVELS, AvoidLevel,
                              DecisionTreeController, ForwardLevel, GoalLevel, MapLevel,
                              PluginError, available_controllers, available_levels,
                              load_controller, load_level)
from exmor.behaviours.registry import registered_names

from .helpers import percept


@pytest.fixture
def install(tmp_path, monkeypatch):
    """Install a fake distribution (a *.dist-info folder and its module) on sys.path."""

    def make(entry_points: str, module_source: str = "", *, dist: str = "student-plugin",
             version: str = "1.2") -> str:
        module = f"student_plugin_{uuid.uuid4().hex[:8]}"
        (tmp_path / f"{module}.py").write_text(textwrap.dedent(module_source), "utf-8")
        info = tmp_path / f"{dist.replace('-', '_')}-{version}.dist-info"
        info.mkdir()
        (info / "METADATA").write_text(
            f"Metadata-Version: 2.1\nName: {dist}\nVersion: {version}\n", "utf-8")
        (info / "entry_points.txt").write_text(
            textwrap.dedent(entry_points).format(module=module), "utf-8")
        monkeypatch.syspath_prepend(str(tmp_path))
        return module

    return make


WANDER = """
    from exmor.behaviours import MotionCommand, Proposal

    class WanderLevel:
        name = "wander"
        passive = False

        def propose(self, percept):
            return Proposal(MotionCommand(30.0, 10.0), fired="wander")

    class Steady:
        name = "steady"
        reads = frozenset()

        def decide(self, inputs):
            return None

    NOT_A_CLASS = 42

    class NoPropose:
        name = "nothing"
"""


def test_the_built_ins_are_there():
    from exmor.behaviours.explore.following import FollowWallLevel

    assert available_levels() == {"avoid": AvoidLevel, "forward": ForwardLevel,
                                  "map": MapLevel, "goal": GoalLevel,
                                  "follow-wall": FollowWallLevel}
    assert available_controllers() == {"rules": DecisionTreeController}
    assert load_level("goal") is GoalLevel and load_controller("rules") is DecisionTreeController


def test_a_registered_level_and_controller_are_found_and_loaded(install):
    install(f"""
        [{ENTRY_POINT_LEVELS}]
        wander = {{module}}:WanderLevel
        [{ENTRY_POINT_CONTROLLERS}]
        steady = {{module}}:Steady
    """, WANDER)
    wander = load_level("wander")
    assert wander.__name__ == "WanderLevel"
    assert wander().propose(percept()).fired == "wander"
    assert available_levels()["wander"] is wander
    assert set(available_levels()) == {"avoid", "forward", "map", "goal", "follow-wall",
                                       "wander"}
    assert load_controller("steady")().decide({}) is None
    assert "steady" in available_controllers()
    assert registered_names(ENTRY_POINT_LEVELS) == ("wander",)


def test_an_unknown_name_lists_what_exists(install):
    install(f"[{ENTRY_POINT_LEVELS}]\nwander = {{module}}:WanderLevel\n", WANDER)
    with pytest.raises(ValueError) as info:
        load_level("fly")
    assert str(info.value) == ("there is no level 'fly'; the levels are avoid, follow-wall, "
                               "forward, goal, map, wander")
    with pytest.raises(ValueError, match="there is no controller 'fuzzy'; the controllers "
                                         "are rules"):
        load_controller("fuzzy")


def test_a_plugin_that_fails_to_import_is_named_with_its_distribution(install):
    module = install(f"[{ENTRY_POINT_LEVELS}]\nbroken = {{module}}:Broken\n",
                     "import a_module_that_does_not_exist\n", dist="bad-plugin", version="0.3")
    with pytest.raises(PluginError) as info:
        load_level("broken")
    message = str(info.value)
    assert message == (
        f"cannot load the level 'broken' (broken = {module}:Broken, group exmor.levels, "
        "from the distribution bad-plugin 0.3): ModuleNotFoundError: No module named "
        "'a_module_that_does_not_exist'")
    assert info.value.__cause__ is None and info.value.__suppress_context__
    with pytest.raises(PluginError, match="bad-plugin 0.3"):
        available_levels()
    assert load_level("avoid") is AvoidLevel  # other levels still load


def test_a_plugin_naming_a_missing_attribute_is_reported(install):
    install(f"[{ENTRY_POINT_CONTROLLERS}]\nghost = {{module}}:Ghost\n", WANDER)
    with pytest.raises(PluginError, match=r"cannot load the controller 'ghost' .*"
                                          r"student-plugin 1.2\): AttributeError"):
        load_controller("ghost")


def test_a_plugin_that_is_not_a_class_or_lacks_its_method_is_reported(install):
    install(f"""
        [{ENTRY_POINT_LEVELS}]
        number = {{module}}:NOT_A_CLASS
        hollow = {{module}}:NoPropose
    """, WANDER)
    with pytest.raises(PluginError, match="gives 42, but a level must be a class"):
        load_level("number")
    with pytest.raises(PluginError, match="has no `propose` method, so it is not a level"):
        load_level("hollow")


def test_a_plugin_may_not_take_a_built_in_name(install):
    install(f"[{ENTRY_POINT_LEVELS}]\navoid = {{module}}:WanderLevel\n", WANDER)
    with pytest.raises(PluginError, match="takes the name of the built-in level 'avoid'"):
        available_levels()
    assert load_level("avoid") is AvoidLevel
