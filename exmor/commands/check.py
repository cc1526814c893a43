"""`exmor check FILE…`: show every problem of rule files, or print them in canonical form.

Exit status 0 when no file has errors (warnings are fine), 1 otherwise. On a terminal the
diagnostics show the source line with a caret under the problem, in colour unless
NO_COLOR is set; piped, they are one line each (FILE:LINE:COL: error: message).
With --format the canonical text goes to stdout and the diagnostics to stderr, so that
`exmor check --format a.rules > b.rules` writes only rules.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from pathlib import Path
from typing import Any, TextIO

from exmor.commands import SUMMARIES
from exmor.file_options import file_name
from exmor.language.diagnostics import Diagnostic, render_all
from exmor.language.header import declared_level
from exmor.language.limits import DEFAULT_LIMITS, OutputLimits
from exmor.language.names import DEFAULT_NAMES
from exmor.language.names_file import NamesFileError, load_names_with_warnings
from exmor.language.text import read_controller_text, split_lines
from exmor.language.vocabulary import LEVELS_WITH_GOAL
from exmor.language_registry import language_of
from exmor.session.controller_arguments import PATTERN_CHARACTERS, InputError, expand_argument
from exmor.session.options import OptionsError, load_options
from exmor.text_file import NotUtf8Error, read_text
from exmor.toml_reader import TomlError, read_toml

_LEVEL_HELP = ("check for this level: " + ", ".join(
    f"{name} ({'with' if goal else 'no'} goal)" for name, goal in LEVELS_WITH_GOAL.items())
    + "; without it, the level the file's `// level: NAME` header names, as the window "
      "does; without either, every variable is allowed")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add `check` to an argparse subparsers object; it runs `run_check`."""
    parser: argparse.ArgumentParser = subparsers.add_parser(
        "check", help=SUMMARIES["check"],
        description="Check decision-tree rule files and show all their problems at once.")
    parser.add_argument("files", nargs="+", metavar="FILE",
                        help="rule files (.rules) and fuzzy controllers (.fcl), folders "
                             "(every such file under one) or patterns such as "
                             "'hand-ins/*/goal.rules'")
    parser.add_argument("--format", action="store_true",
                        help="print each file in canonical form (comments kept)")
    parser.add_argument("--names", metavar="OPTIONS.toml", type=file_name,
                        help="named values to use instead of the defaults")
    parser.add_argument("--level", choices=list(LEVELS_WITH_GOAL), help=_LEVEL_HELP)
    parser.set_defaults(func=run_check)
    return parser


def run_check(args: argparse.Namespace, *, out: TextIO | None = None,
              err: TextIO | None = None) -> int:
    """Check `args.files`; 1 if any has errors (or the names file is bad), else 0."""
    out = out or sys.stdout
    err = err or sys.stderr
    report = err if args.format else out
    terminal = _isatty(report)
    colour = terminal and not os.environ.get("NO_COLOR")
    names, limits, refused = DEFAULT_NAMES, DEFAULT_LIMITS, ()
    if args.names:
        try:
            names, warnings = load_names_with_warnings(args.names)
        except NamesFileError as exc:
            _print(report, exc.diagnostics, terminal, colour, {})
            return 1
        _print(report, warnings, terminal, colour, {})
        limits, refused = _limits_of(args.names)
        for problem in refused:  # what `run --options` would refuse the file for
            print(_PLACE.sub(r"\1: error: ", problem, count=1), file=report)
    files, failed = _files_to_check(args.files, report)
    failed |= bool(refused)
    for path in files:
        text, problems = read_controller_text(path)
        if text is None:
            _print(report, problems, terminal, colour, {})
            failed = True
            continue
        language = language_of(path)
        header = declared_level(text)
        from_header = args.level is None and header in LEVELS_WITH_GOAL
        level = header if from_header else args.level
        result = language.check(text, path, names=names, level=level, limits=limits)
        _print(report, result.diagnostics, terminal, colour, {path: split_lines(text)})
        which = f" (level {level}, from its header)" if from_header else ""
        if result.program is None:
            failed = True
            if not args.format:
                print(f"{path}: {_count(result.errors, 'error')}"
                      + (f", {_count(result.warnings, 'warning')}" if result.warnings else "")
                      + which, file=out)
            continue
        if args.format:
            if len(files) > 1:
                print(f"==> {path} <==", file=out)
            out.write(language.format(result.program))
        else:
            rules = _count(result.program.rules, "rule")
            status = (f"{rules}, {_count(result.warnings, 'warning')}" if result.warnings
                      else f"ok, {rules}")
            print(f"{path}: {status}{which}", file=out)
    return 1 if failed else 0


def _files_to_check(arguments: list[str], report: TextIO) -> tuple[list[str], bool]:
    """The files the arguments name: a folder's controller files, a pattern's (one the
    shell did not expand: cmd, PowerShell), every other argument as given; and True when
    a folder or pattern named none (said on `report`)."""
    files: list[str] = []
    failed = False
    for given in arguments:
        argument = Path(given)
        if not given.strip():  # an empty name (read_controller_text says so), not "."
            files.append(given)
        elif argument.is_dir() or (not argument.exists() and any(
                character in given for character in PATTERN_CHARACTERS)):
            try:
                files += [str(path) for path in expand_argument(argument)]
            except InputError as exc:
                print(f"{exc.argument}: error: {exc.reason}", file=report)
                failed = True
        else:
            files.append(given)
    return files, failed


_PLACE = re.compile(r"^(.*?:\d+:\d+): (?!error: )")


def _limits_of(options_path: Path) -> tuple[OutputLimits, tuple[str, ...]]:
    """What the wheels drive by the options file (its robot model, [motor] speed_limit and
    [robot] wheel_base), and the options loader's problems with it: a file with problems
    gives what it sets right, the defaults for the rest. (Named values right, a
    speed_limit of 0 was "ok" here and refused by `run --options`.)"""
    try:
        return load_options(options_path).output_limits(), ()
    except OptionsError as exc:  # what the file sets right, below
        return _partial_limits(options_path), tuple(exc.problems)


def _partial_limits(options_path: Path) -> OutputLimits:
    """The limits of an options file the loader refuses: its [motor] speed_limit and
    [robot] wheel_base where they are right, the defaults for the rest."""
    try:
        data = read_toml(read_text(options_path))
    except (OSError, NotUtf8Error, TomlError):
        return DEFAULT_LIMITS
    motor, robot = data.get("motor", {}), data.get("robot", {})
    limit = motor.get("speed_limit") if isinstance(motor, dict) else None
    base = robot.get("wheel_base") if isinstance(robot, dict) else None
    good_limit = type(limit) is int and 1 <= limit <= 127
    good_base = type(base) in (int, float) and 40 <= base <= 70
    return OutputLimits(limit if good_limit else DEFAULT_LIMITS.speed_limit,
                        float(base) if good_base else DEFAULT_LIMITS.wheel_base)


def _print(stream: TextIO, diagnostics: tuple[Diagnostic, ...] | list[Diagnostic],
           terminal: bool, colour: bool, sources: dict[str, list[str]]) -> None:
    if diagnostics:
        print(render_all(diagnostics, terminal=terminal, colour=colour, sources=sources),
              file=stream)


def _count(items: tuple[Any, ...] | list[Any], noun: str) -> str:
    return f"{len(items)} {noun}{'' if len(items) == 1 else 's'}"


def _isatty(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False
