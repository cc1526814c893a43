"""`exmor replay`: a recorded run log in a window, with a time slider (or one picture)."""

from __future__ import annotations

import argparse
import sys

from exmor.commands import SUMMARIES
from exmor.coordinate_options import finite_number
from exmor.file_options import file_name, output_file


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "replay", help=SUMMARIES["replay"],
        description="Open a run log (`exmor run --log`, or the window's runs folder) with a "
                    "time slider and Play: the pose, the paths, the sensors, the level and "
                    "rule, and the map as it was.")
    p.add_argument("log", type=file_name, help="the run log, a .csv (its .json beside it)")
    p.add_argument("--at", type=finite_number, metavar="SECONDS",
                   help="with --screenshot: the moment to show (default: the end)")
    p.add_argument("--screenshot", type=output_file, metavar="FILE.png",
                   help="save the window at --at as a picture and quit")
    p.set_defaults(func=replay_command)


def replay_command(args: argparse.Namespace) -> int:
    from exmor.gui.arguments import screenshot_problem

    if args.screenshot is not None and (problem := screenshot_problem(args.screenshot)):
        print(f"exmor replay: {problem}", file=sys.stderr)
        return 2
    from exmor.gui.replay_window import replay_main  # Qt is loaded only here

    return replay_main(args.log, screenshot=args.screenshot, at=args.at)
