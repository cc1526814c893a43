"""The controller languages ExmoR reads, each registered once, found by a file's suffix.

Whatever must know a controller file's language asks here and nowhere else: the window's
editor (checking, colouring, file dialogs), `exmor check` (checking, formatting), the
session (building a level's controller) and `exmor compare` (collecting files). A new
language is one more entry in LANGUAGES.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Collection
from dataclasses import dataclass
from typing import Any

from exmor.behaviours.controllers import (DecisionTreeController, FuzzyController,
                                          SlotController)
from exmor.fuzzy import FuzzySlot, compile_fcl, format_fcl
from exmor.fuzzy.highlight import highlight_line as highlight_fcl
from exmor.language import (DEFAULT_NAMES, CheckResult, NamedValues, OutputLimits, Slot,
                            read_controller_text)
from exmor.rules import ProgramSlot, compile_rules, format_program
from exmor.rules.highlight import highlight_line as highlight_rules

Highlight = Callable[[str, Collection[str], "str | None"],
                     tuple[list[tuple[int, int, str]], "str | None"]]
"""One line, the named values, the state the line before left → the parts to colour
([start, end) characters, a style) and the state for the next line."""


@dataclass(frozen=True)
class Language:
    """One controller language: how its files are named, checked, written and run."""

    key: str  # "rules", "fuzzy"
    suffix: str  # ".rules": the file suffix that names the language, in any case
    noun: str  # "rule file": what a file of it is called in messages
    kind: str  # "a decision tree from a rule file": what a level runs from such a file
    files: str  # "Rule files": what a file dialog calls them
    compile: Callable[..., CheckResult]  # (text, source, *, names, level[, limits])
    format: Callable[[Any], str]  # a compiled program as canonical text, comments kept
    controller: type[SlotController]  # the level's controller that runs its programs
    slot: type[Slot]
    highlight: Highlight
    warns_beyond_limits: bool  # whether `compile` takes what the wheels drive

    @property
    def file_filter(self) -> str:
        """`Rule files (*.rules)`, for a file dialog."""
        return f"{self.files} (*{self.suffix})"

    def check(self, text: str, source: str, *, names: NamedValues = DEFAULT_NAMES,
              level: str | None = None, limits: OutputLimits | None = None) -> CheckResult:
        """Compile `text` for `level`: a program, or every diagnostic saying why none.
        `limits` (what the wheels drive) gives beyond-limit warnings where the language
        has them."""
        extra = {"limits": limits} if limits is not None and self.warns_beyond_limits else {}
        return self.compile(text, source, names=names, level=level, **extra)

    def load_controller(self, path: str | os.PathLike[str], *, level: str,
                        names: NamedValues = DEFAULT_NAMES) -> SlotController:
        """The level's controller from the file at `path`; RulesError with every
        diagnostic when it cannot be read or has errors."""
        return self.controller.from_file(path, level=level, names=names)

    def runs(self, controller: SlotController) -> bool:
        """Whether a running controller holds a program of this language (so a text of
        it can be swapped in between two ticks)."""
        return isinstance(controller.slot, self.slot)


RULES = Language("rules", ".rules", "rule file", "a decision tree from a rule file",
                 "Rule files", compile_rules, format_program, DecisionTreeController,
                 ProgramSlot, highlight_rules, warns_beyond_limits=True)
FUZZY = Language("fuzzy", ".fcl", "fuzzy controller",
                 "a fuzzy controller from an IEC 61131-7 file", "Fuzzy controllers",
                 compile_fcl, format_fcl, FuzzyController, FuzzySlot, highlight_fcl,
                 warns_beyond_limits=False)

LANGUAGES: tuple[Language, ...] = (RULES, FUZZY)
"""Every language, the default (what a file of no known suffix is read as) first."""

SUFFIXES: tuple[str, ...] = tuple(language.suffix for language in LANGUAGES)


def known_language(path: str | os.PathLike[str] | None) -> Language | None:
    """The language a file's suffix names (in any case), or None for any other file. A
    `.txt` after it does not count: Notepad adds one (`goal.rules.txt`), and Windows hides
    it, so a student's fuzzy controller saved so is still read as one."""
    if path is None:
        return None
    name = os.fspath(path).lower().removesuffix(".txt")
    return next((lang for lang in LANGUAGES if name.endswith(lang.suffix)), None)


def language_of(path: str | os.PathLike[str] | None) -> Language:
    """The language of a file (or of an editor's text with no file): by its suffix, and
    the rule language for any other name."""
    return known_language(path) or LANGUAGES[0]


def open_filters() -> str:
    """The filters of an Open dialog: every controller, then each language, then all."""
    patterns = " ".join(f"*{suffix}" for suffix in SUFFIXES)
    each = ";;".join(language.file_filter for language in LANGUAGES)
    return f"Controllers ({patterns});;{each};;All files (*)"
