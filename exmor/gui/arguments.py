"""The window's command-line options, without Qt: `exmor gui` declares them before it
knows whether the window will open, and `exmor run` must never load Qt."""

from __future__ import annotations

import argparse
from pathlib import Path

from exmor.coordinate_options import finite_number, whole_number
from exmor.file_options import file_name, output_file
from exmor.session.robot_choice import add_robot_option


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """--world | --port, --robot, --baud, --options, and the presets (level, rules, goal,
    start)."""
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--world", type=file_name, help="world TOML file for the twin "
                       "(default: the built-in open arena for the goal level, the built-in "
                       "empty box for the others)")
    where.add_argument("--port", metavar="DEVICE",
                       help="a robot's serial device (or a ksim:// URL) instead of the twin")
    add_robot_option(parser, "driven, on the twin or on the port (the connect dialog "
                     "changes it)")
    parser.add_argument("--baud", type=whole_number(1, "a baud rate"), default=None,
                        help="the robot's baud rate (default: the options file's)")
    parser.add_argument("--options", type=file_name, default=None,
                        help="options file (default: the one in your config folder)")
    parser.add_argument("--level", choices=("avoid", "forward", "map", "goal", "explore"),
                        help="the level to run")
    parser.add_argument("--rules", type=file_name,
                        help="rule file (or .fcl) for the chosen level's controller")
    parser.add_argument("--goal", metavar="X,Y[,H]", help="the goal, relative to the start")
    parser.add_argument("--start", action="store_true", help="start the run at once")
    parser.add_argument("--run-for", type=finite_number, metavar="SECONDS",
                        help="with --screenshot: how long to run first (simulated seconds)")
    parser.add_argument("--screenshot", type=output_file, metavar="FILE.png",
                        help="run headless for --run-for seconds, save the window as a "
                             "picture and quit (for docs, handouts and tests)")


def to_argv(args: argparse.Namespace) -> list[str]:
    """The parsed options back as arguments, to hand to `exmor.gui.app.main`.

    Each as one `--flag=value` word: a value that starts with "-" (the goal -300,350, a
    file named -x.toml) stays that option's value when the words are parsed again."""
    argv: list[str] = []
    for flag in ("world", "port", "robot", "baud", "options", "level", "rules", "goal",
                 "run_for", "screenshot"):
        value = getattr(args, flag, None)
        if value is not None:
            argv.append(f"--{flag.replace('_', '-')}={value}")
    if getattr(args, "start", False):
        argv.append("--start")
    return argv


def screenshot_problem(path: Path) -> str | None:
    """Why a picture cannot be saved at `path`, found before the run spends its seconds
    (Qt's own save only says no, afterwards); None when it can be tried."""
    from exmor.file_kinds import PICTURES
    from exmor.output_places import OutputPlace, OutputPlaceError, check_places

    kind = PICTURES.get(path.suffix.lower())
    if kind is None:
        return (f"--screenshot {path}: the picture's format is read from its suffix, one of "
                f"{', '.join(PICTURES)}")
    try:
        check_places([OutputPlace("--screenshot", path, kind=kind)])
    except OutputPlaceError as exc:
        return str(exc)
    return None


def save_picture(widget, path: Path, picture_format: str | None = None) -> bool:
    """Save `widget` as the picture `path`, marked as ExmoR's so that the next screenshot
    may replace it; the format is the suffix's unless given. The file is replaced whole or
    not at all (Qt's own save empties it first, and then may fail). False on failure."""
    from PySide6.QtCore import QBuffer, QIODevice

    from exmor.atomic import write_bytes_atomically
    from exmor.file_kinds import MARK, PICTURE_TEXT_KEY

    image = widget.grab().toImage()
    image.setText(PICTURE_TEXT_KEY, MARK)
    buffer = QBuffer()
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    if not image.save(buffer, picture_format or path.suffix.lstrip(".").upper() or None):
        return False
    try:
        write_bytes_atomically(path, bytes(buffer.data()))  # creates its folders
    except OSError:
        return False
    return True
