"""Each compared file checked before any trial: does it compile for the exercise's level,
and does its `level:` header say it was written for that level?

A file that does not compile takes no part in the trials but stays in the table, with its
first errors, so that one student's typo does not cost the class its ranking. A header
that names another level is only a warning: the file runs, but the teacher learns that
the student probably handed in the wrong file.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace
from pathlib import Path

from exmor.language import declared_level, read_controller_text
from exmor.language_registry import RULES, known_language
from exmor.rules import compile_rules
from exmor.rules.program import Program
from exmor.rules.syntax import Jump
from exmor.session.compare_exercise import Exercise
from exmor.session.experiment import Experiment, controller_problem

log = logging.getLogger(__name__)

FIRST_ERRORS = 3
"""How many of a broken file's messages the table and the report show."""


@dataclass(frozen=True)
class FileCheck:
    path: Path
    errors: tuple[str, ...] = ()  # FILE:LINE:COL messages; empty when the file compiles
    level_warning: str = ""  # FILE:LINE:COL: warning: …, when the header names another level
    same_as: str = ""  # the name of an earlier file with the same program, if any

    @property
    def compiles(self) -> bool:
        return not self.errors

    @property
    def first_errors(self) -> tuple[str, ...]:
        return self.errors[:FIRST_ERRORS]


def header_level(text: str) -> tuple[str, int, int] | None:
    """The level a file's `level:` header names, with its line and column (1-based), or
    None when it names none."""
    for number, line in enumerate(text.splitlines(), 1):
        level = declared_level(line)
        if level is not None:
            return level, number, _column(line, level)
    return None


def _column(line: str, level: str) -> int:
    """Where `level: LEVEL` starts in `line` (1-based): the first `level:` that begins a
    word and is followed by that name."""
    at = line.find("level:")
    while at >= 0:
        starts_word = at == 0 or not (line[at - 1].isalnum() or line[at - 1] == "_")
        if starts_word and declared_level(line[at:]) == level:
            return at + 1
        at = line.find("level:", at + 1)
    return 1


def level_warning(path: Path, exercise: Exercise) -> str:
    """`FILE:LINE:COL: warning: …` when the file's header names a level this exercise does
    not compare; "" when it names the right one, none, or the file cannot be read."""
    text, _ = read_controller_text(path)
    found = header_level(text) if text is not None else None
    if found is None or found[0] in exercise.declared_levels:
        return ""
    level, line, col = found
    return (f"{path}:{line}:{col}: warning: the header says `level: {level}`, but "
            f"--level {exercise.name} compares {exercise.role} controllers")


def mark_same_programs(checks: list[FileCheck], names: list[str], base: Experiment,
                       exercise: Exercise) -> list[FileCheck]:
    """`checks`, each rule file whose program equals an earlier one's marked with that
    file's name: the same decision tree whatever the comments, the layout, the order of
    the assignments and the rules' numbers (`decision_tree`), so a teacher sees hand-ins
    that are one solution. Fuzzy controllers and files that do not compile are left as
    they are."""
    first: dict[tuple, str] = {}
    marked = []
    for check, name in zip(checks, names):
        program = _rules_program(check, base, exercise) if check.compiles else None
        if program is not None and program in first:
            check = replace(check, same_as=first[program])
        elif program is not None:
            first[program] = name
        marked.append(check)
    return marked


def _rules_program(check: FileCheck, base: Experiment, exercise: Exercise) -> tuple | None:
    if known_language(check.path) is not RULES:
        return None
    text, _ = read_controller_text(check.path)
    program = None if text is None else compile_rules(
        text, str(check.path), level=exercise.role, names=base.options.names).program
    return None if program is None else decision_tree(program)


def decision_tree(program: Program) -> tuple:
    """The program as the tree it evaluates, its rules renumbered in the order a walk from
    the start meets them (rules no walk reaches left out): 0, 1 jumping to 1 is 10, 20
    jumping to 20. Tests, outcomes and named values compare as `Program` does."""
    order: dict[int, int] = {}
    waiting = [program.start]
    while waiting:
        number = waiting.pop(0)
        if number in order:
            continue
        order[number] = len(order)
        waiting += [o.target for o in program.rule(number).outcomes() if isinstance(o, Jump)]

    def outcome(o):
        return ("jump", order[o.target]) if isinstance(o, Jump) else o

    rules = (program.rule(number) for number in order)
    return (program.names, tuple((r.tests, outcome(r.then), outcome(r.otherwise))
                                 for r in rules))


def check_file(base: Experiment, exercise: Exercise, path: Path) -> FileCheck:
    """Compile `path` as the exercise's controller (opening nothing but the file)."""
    try:
        problem = controller_problem(base, exercise.role, path)
    except Exception as exc:  # a fault of ours in one file costs the class nothing else
        log.debug("checking %s failed", path, exc_info=True)  # (shown with -v)
        problem = (f"{path}: error: ExmoR could not check this file ({type(exc).__name__}: "
                   f"{exc}); please report it with the file")
    lines = problem.splitlines() if problem else []
    errors = tuple(sorted(lines, key=lambda line: ": error: " not in line))  # errors first
    warning = level_warning(path, exercise) if path.exists() else ""
    return FileCheck(path, errors, warning)
