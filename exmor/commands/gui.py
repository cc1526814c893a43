"""`exmor gui`: the window (also what `exmor` alone starts); Qt is loaded only when it
opens, so every other command starts without it."""

from __future__ import annotations

import argparse

from exmor.commands import SUMMARIES


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    from exmor.gui.arguments import add_arguments  # no Qt in there

    p = subparsers.add_parser(
        "gui", help=SUMMARIES["gui"],
        description="Open the ExmoR window, on the twin unless a port is given.")
    add_arguments(p)
    p.set_defaults(func=gui_command)


def gui_command(args: argparse.Namespace) -> int:
    from exmor.gui.app import main as gui_main  # Qt is loaded only here
    from exmor.gui.arguments import to_argv

    return gui_main(to_argv(args))
