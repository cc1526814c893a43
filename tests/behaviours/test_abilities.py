"""What a level can do: `has` answers as `isinstance` on the runtime-checkable protocols."""

from types import SimpleNamespace
from typing import Protocol, runtime_checkable

import pytest

from exmor.behaviours import abilities
from exmor.behaviours.percept import Goal
from exmor.session.experiment import Experiment, build_session

@runtime_checkable
class Blinks(abilities.Finishes, Protocol):
    """An ability a plugin declares in its own module, on top of one of ours."""

    leds: int

    def blink(self) -> None: ...


ABILITIES = (Blinks, abilities.SteersGoal, abilities.Finishes, abilities.Reports, abilities.Explores,
             abilities.CorrectsPose, abilities.Pictured, abilities.Renamable,
             abilities.Slotted, abilities.Driven)


def _candidates():
    """Every level, controller and slot the shipped stacks build, and objects a plugin
    might hand over: some members, all of them, a method set to None, a property."""
    found = []
    for level, extra in (("avoid", {}), ("forward", {}), ("map", {}),
                         ("goal", {"goal": Goal(300, 0)}), ("explore", {}),
                         ("forward", {"plugin_levels": ("follow-wall",)})):
        session = build_session(Experiment(level=level, **extra))
        try:
            for item in session.levels:
                found.append(item)
                controller = getattr(item, "controller", None)
                if controller is not None:
                    found += [controller, getattr(controller, "slot", None)]
        finally:
            session.close()

    class Outcome:
        finished = None

        @property
        def finish_outcome(self):
            return "explored"

    found += [None, 3, SimpleNamespace(), SimpleNamespace(finished=None),
              SimpleNamespace(report_key="x", report=lambda: {}),
              SimpleNamespace(report_key="x", report=None),
              SimpleNamespace(report_key="x", report=lambda: {}, finish_time=None),
              SimpleNamespace(picture_key=lambda: (), picture=lambda: None),
              SimpleNamespace(picture_key=lambda: ()), SimpleNamespace(set_names=print),
              SimpleNamespace(slot=None, controller=None, goal_level=None,
                              pose_correction=None), Outcome(),
              SimpleNamespace(finished=None, finish_outcome="done", leds=2, blink=print),
              SimpleNamespace(finished=None, finish_outcome="done", leds=2)]
    return found


@pytest.mark.parametrize("ability", ABILITIES, ids=lambda a: a.__name__)
def test_has_answers_as_isinstance_does(ability):
    candidates = _candidates()
    answers = [abilities.has(c, ability) for c in candidates]
    assert answers == [isinstance(c, ability) for c in candidates]
    assert any(answers) and not all(answers)  # both answers occur for each ability


def test_a_plain_class_is_asked_as_isinstance_asks():
    from exmor.behaviours.levels import AvoidLevel, GoalLevel

    candidates = _candidates()
    for kind in (GoalLevel, AvoidLevel):
        answers = [abilities.has(c, kind) for c in candidates]
        assert answers == [isinstance(c, kind) for c in candidates]
        assert any(answers) and not all(answers)
