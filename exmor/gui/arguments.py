"""The window's command-line options, without Qt: `exmor gui` declares them before it
knows whether the window will open, and `exmor run` must never load Qt."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """--world | --port, --baud, --options."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--world", type=Path, help="world TOML file for the twin "
                       "(default: the built-in empty box)")
    where.add_argument("--port", metavar="DEVICE",
                       help="a robot's serial device (or a ksim:// URL) instead of the twin")
    parser.add_argument("--baud", type=int, default=None,
                        help="the robot's baud rate (default: the options file's)")
    parser.add_argument("--options", type=Path, default=None,
                        help="options file (default: the one in your config folder)")


def to_argv(args: argparse.Namespace) -> list[str]:
    """The parsed options back as arguments, to hand to `exmor.gui.app.main`."""
    argv: list[str] = []
    for flag in ("world", "port", "baud", "options"):
        value = getattr(args, flag, None)
        if value is not None:
            argv += [f"--{flag}", str(value)]
    return argv
