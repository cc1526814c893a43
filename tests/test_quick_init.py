"""quick_init gives a frozen dataclass a faster __init__ that behaves as the generated one."""

from __future__ import annotations

import dataclasses
import inspect
import pickle
from dataclasses import dataclass, field

import pytest

from exmor.quick_init import quick_init


@dataclass(frozen=True)
class Plain:
    x: float
    y: float = 2.0
    tags: tuple = field(default_factory=tuple)
    seen: list = field(default_factory=list, compare=False)
    hidden: int = field(default=7, init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", float(self.x))


Quick = quick_init(dataclass(frozen=True)(type("Quick", (), {
    "__annotations__": dict(Plain.__annotations__),
    "y": 2.0, "tags": field(default_factory=tuple),
    "seen": field(default_factory=list, compare=False),
    "hidden": field(default=7, init=False),
    "__post_init__": Plain.__post_init__})))


@pytest.mark.parametrize("args, kwargs", [((1,), {}), ((1, 3.0), {}), ((1,), {"tags": (4,)}),
                                          ((), {"x": 5, "seen": [1]})])
def test_the_quick_init_makes_what_the_generated_one_makes(args, kwargs):
    slow, quick = Plain(*args, **kwargs), Quick(*args, **kwargs)
    assert dataclasses.asdict(slow) == dataclasses.asdict(quick)
    assert type(quick.x) is float  # __post_init__ ran
    assert quick.hidden == 7
    assert repr(quick) == repr(slow).replace("Plain", "Quick")


def test_the_instances_stay_frozen_hashable_and_copyable():
    quick = Quick(1, tags=(1, 2))
    with pytest.raises(dataclasses.FrozenInstanceError):
        quick.x = 3.0
    assert hash(quick) == hash(Quick(1, tags=(1, 2)))
    assert quick == Quick(1.0, tags=(1, 2)) and quick != Quick(2)
    assert dataclasses.replace(quick, y=9.0).y == 9.0
    assert pickle.loads(pickle.dumps(quick)) == quick
    assert Quick(1).seen is not Quick(1).seen  # a fresh default each time


def test_the_signature_and_the_errors_are_the_generated_ones():
    assert inspect.signature(Quick) == inspect.signature(Plain)
    with pytest.raises(TypeError):
        Quick()  # x is required
    with pytest.raises(TypeError):
        Quick(1, hidden=3)  # not an init field


def test_only_frozen_dataclasses_without_slots_are_accepted():
    with pytest.raises(TypeError, match="frozen dataclasses"):
        quick_init(dataclass(type("Loose", (), {"__annotations__": {"x": int}})))
    with pytest.raises(TypeError, match="slots"):
        quick_init(dataclass(frozen=True, slots=True)(
            type("Slotted", (), {"__annotations__": {"x": int}})))
