"""The place a running level keeps its program, so the GUI can swap it between two ticks.

One contract for every language: a language's slot names its compiler and nothing else.
The control loop reads `slot.current` (one attribute read, atomic in Python) on its own
thread, every tick; the GUI thread calls `replace` with new text or `set_names` with edited
named values. A text with errors never replaces the running program: the old one keeps
running and the diagnostics say why. Writers take a lock, so a `replace` racing a
`set_names` cannot lose either change.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Collection
from typing import Any

from exmor.language.diagnostics import ERROR, Diagnostic, RulesError
from exmor.language.limits import OutputLimits
from exmor.language.names import DEFAULT_NAMES, NamedValues
from exmor.language.program import CompiledProgram
from exmor.language.result import CheckResult
from exmor.language.vocabulary import level_variables


class Slot:
    """Holds a level's current program; replaced whole, never edited in place.

    A language's slot names its compiler (`_compile`, shaped like `compile_rules`) and
    what its programs are called in messages (`_noun`).
    """

    _compile: Callable[..., CheckResult]
    _noun = "program"

    def __init__(self, program: CompiledProgram | None = None, *,
                 names: NamedValues = DEFAULT_NAMES, level: str | None = None, available: Collection[str] | None = None,
                 limits: OutputLimits | None = None) -> None:
        """`level`/`available` fix the inputs the level gives; every program installed
        here must read only those (checked at install time, not at tick time). `limits`:
        what the wheels drive, for the warnings of `replace` (None: the default options')."""
        self.limits = limits
        self._lock = threading.Lock()
        self._names = names
        self._level = level
        if available is None and level is not None:
            available = level_variables(level)
        self._available = None if available is None else frozenset(available)
        self._generation = 0
        self._current: CompiledProgram | None = None
        if program is not None:
            problems = self.install(program)
            if problems:
                raise RulesError(problems)

    @property
    def current(self) -> Any:
        """The program the next tick runs (None: the level is silent)."""
        return self._current

    @property
    def names(self) -> NamedValues:
        return self._names

    @property
    def level(self) -> str | None:
        return self._level

    @property
    def generation(self) -> int:
        """Counts the swaps: a reader can tell that the program changed since it looked."""
        return self._generation

    def replace(self, text: str, source: str = "<text>") -> list[Diagnostic]:
        """Compile `text`; swap it in only if it has no errors. Returns all diagnostics."""
        with self._lock:
            extra = {} if self.limits is None else {"limits": self.limits}
            result = self._compile(text, source, names=self._names, level=self._level,
                                   available=self._available, **extra)
            if result.program is not None:
                self._swap(result.program)
            return list(result.diagnostics)

    def install(self, program: CompiledProgram) -> list[Diagnostic]:
        """Swap in an already compiled program (re-bound to this slot's named values) if
        it reads only what the level gives; else keep the old one and say why."""
        with self._lock:
            if self._available is not None:
                missing = sorted(program.missing_inputs(self._available))
                if missing:
                    where = f"level `{self._level}`" if self._level else "this level"
                    listed = ", ".join(f"`{m}`" for m in missing)
                    return [Diagnostic(program.source, 0, 0, 0, ERROR,
                                       f"the {self._noun} reads {listed}, which {where} "
                                       "does not give", code="not-available")]
            try:
                bound = program if program.names == self._names else program.rebind(
                    self._names)
            except RulesError as exc:
                return list(exc.diagnostics)
            self._swap(bound)
            return []

    def set_names(self, names: NamedValues) -> list[Diagnostic]:
        """Use new named values from the next tick on: the running program is re-bound
        (no reparsing). If it uses a name the new set lacks, nothing changes."""
        with self._lock:
            program = self._current
            if program is not None:
                try:
                    program = program.rebind(names)
                except RulesError as exc:
                    return list(exc.diagnostics)
            self._names = names
            if program is not None:
                self._swap(program)
            return []

    def clear(self) -> None:
        """No program: the level stays silent."""
        with self._lock:
            self._swap(None)

    def _swap(self, program: CompiledProgram | None) -> None:
        self._current = program
        self._generation += 1
