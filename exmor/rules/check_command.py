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
import sys
from typing import Any, TextIO

from exmor.fuzzy.compiler import compile_fcl
from exmor.fuzzy.formatter import format_fcl
from exmor.rules.compiler import compile_rules, read_rules_text
from exmor.rules.diagnostics import Diagnostic, render_all
from exmor.rules.formatter import format_program
from exmor.rules.names import DEFAULT_NAMES
from exmor.rules.names_file import NamesFileError, load_names
from exmor.rules.parser import split_lines
from exmor.rules.vocabulary import LEVELS_WITH_GOAL

_LEVEL_HELP = ("check for this level: " + ", ".join(
    f"{name} ({'with' if goal else 'no'} goal)" for name, goal in LEVELS_WITH_GOAL.items())
    + "; without it every variable is allowed")


def add_check_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add `check` to an argparse subparsers object; it runs `run_check`."""
    parser: argparse.ArgumentParser = subparsers.add_parser(
        "check", help="check rule files and fuzzy controllers and show every problem",
        description="Check decision-tree rule files and show all their problems at once.")
    parser.add_argument("files", nargs="+", metavar="FILE", help="rule files (.rules) and fuzzy controllers (.fcl)")
    parser.add_argument("--format", action="store_true",
                        help="print each file in canonical form (comments kept)")
    parser.add_argument("--names", metavar="OPTIONS.toml",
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
    names = DEFAULT_NAMES
    if args.names:
        try:
            names = load_names(args.names)
        except NamesFileError as exc:
            _print(report, exc.diagnostics, terminal, colour, {})
            return 1
    failed = False
    for path in args.files:
        text, problems = read_rules_text(path)
        if text is None:
            _print(report, problems, terminal, colour, {})
            failed = True
            continue
        fuzzy = path.lower().endswith(".fcl")
        compile_file = compile_fcl if fuzzy else compile_rules
        result = compile_file(text, path, names=names, level=args.level)
        _print(report, result.diagnostics, terminal, colour, {path: split_lines(text)})
        if result.program is None:
            failed = True
            if not args.format:
                print(f"{path}: {_count(result.errors, 'error')}"
                      + (f", {_count(result.warnings, 'warning')}" if result.warnings else ""),
                      file=out)
            continue
        if args.format:
            if len(args.files) > 1:
                print(f"==> {path} <==", file=out)
            out.write(format_fcl(result.program) if fuzzy else format_program(result.program))
        else:
            rules = _count(result.program.rules, "rule")
            status = (f"{rules}, {_count(result.warnings, 'warning')}" if result.warnings
                      else f"ok, {rules}")
            print(f"{path}: {status}", file=out)
    return 1 if failed else 0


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
