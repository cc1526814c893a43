"""The `exmor` command line: one entry point, one subcommand per job."""

from __future__ import annotations

import argparse
import logging
import signal
import sys
from collections.abc import Sequence

from exmor import __version__
from exmor.coordinate_options import ExmorArgumentParser

EXIT_INTERRUPTED = 128 + signal.SIGINT  # 130, as shells report Ctrl-C


def build_parser() -> argparse.ArgumentParser:
    parser = ExmorArgumentParser(
        prog="exmor",
        description="ExmoR: test control algorithms on a Khepera I robot or on its twin. "
                    "Without a command it opens the window (`exmor gui`).",
    )
    parser.add_argument("--version", action="version", version=f"exmor {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log more detail to stderr")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    from exmor.commands import calibrate, check, compare, gui, ports, replay, run, twin

    for command in (ports, check, run, compare, calibrate, twin, gui, replay):
        command.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    try:  # Ctrl-C while the commands' modules load: no traceback either
        parser = build_parser()
        args = parser.parse_args(argv)
    except KeyboardInterrupt:
        print("exmor: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO,
                        format="exmor: %(message)s", stream=sys.stderr)
    try:
        if args.command is None:  # `exmor` alone opens the window
            from exmor.commands.gui import gui_command

            return gui_command(argparse.Namespace())
        return args.func(args)
    except KeyboardInterrupt:  # Ctrl-C where a command has no handler of its own
        print(f"exmor {args.command or 'gui'}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
