"""A faster `__init__` for the frozen dataclasses the control loop makes every tick.

A frozen dataclass's generated `__init__` sets each field through `object.__setattr__`,
since its own `__setattr__` refuses; for a class without slots that ends by writing the
instance's dict. The loop builds some ten such records a tick (the percept, the proposals,
the tick's record), and going through `object.__setattr__` field by field was 4 % of a
goal tick (`benchmarks/bench_instructions.py`). `quick_init` gives a class an `__init__`
that writes the dict at once: the same signature, defaults and default factories, and
`__post_init__` called last, as the generated one does. The instances stay frozen.
"""

from __future__ import annotations

import dataclasses
from typing import TypeVar

T = TypeVar("T")


def quick_init(cls: type[T]) -> type[T]:
    """Replace a frozen dataclass's `__init__` (use below `@dataclass(frozen=True)`)."""
    params = getattr(cls, "__dataclass_params__", None)
    if params is None or not params.frozen:
        raise TypeError(f"{cls.__name__}: quick_init is for frozen dataclasses")
    if "__slots__" in cls.__dict__:
        raise TypeError(f"{cls.__name__}: a class with slots has no instance dict to write")
    # the generated __init__'s marker for "use the default factory" (shown as <factory>)
    factory_marker = dataclasses._HAS_DEFAULT_FACTORY  # type: ignore[attr-defined]
    names: dict[str, object] = {"_FACTORY": factory_marker}
    annotations: dict[str, object] = {}
    arguments, lines = [], ["d = self.__dict__"]
    for field in cls.__dataclass_fields__.values():  # type: ignore[attr-defined]
        if field._field_type is not dataclasses._FIELD:  # type: ignore[attr-defined]
            raise TypeError(f"{cls.__name__}.{field.name}: InitVar and ClassVar fields "
                            "are not supported")
        if field.kw_only:
            raise TypeError(f"{cls.__name__}.{field.name}: keyword-only fields are not "
                            "supported")
        name, default, factory = field.name, field.default, field.default_factory
        if default is not dataclasses.MISSING:
            names[f"_default_{name}"] = default
            value = f"_default_{name}"
        elif factory is not dataclasses.MISSING:
            names[f"_factory_{name}"] = factory
            value = f"_factory_{name}()"
        else:
            value = None
        if not field.init:  # set from its default, never an argument
            if value is not None:
                lines.append(f"d[{name!r}] = {value}")
            continue
        if factory is not dataclasses.MISSING:
            arguments.append(f"{name}=_FACTORY")
            lines.append(f"if {name} is _FACTORY: {name} = {value}")
        else:
            arguments.append(name if value is None else f"{name}={value}")
        annotations[name] = field.type
        lines.append(f"d[{name!r}] = {name}")
    if hasattr(cls, "__post_init__"):
        lines.append("self.__post_init__()")
    source = f"def __init__(self, {', '.join(arguments)}):\n    " + "\n    ".join(lines)
    exec(source, names)  # the way dataclasses itself builds __init__
    init = names["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"  # type: ignore[attr-defined]
    init.__doc__ = cls.__init__.__doc__
    init.__annotations__ = {**annotations, "return": None}
    cls.__init__ = init  # type: ignore[misc]
    return cls
