"""The `exmor` command line: one entry point, one subcommand per job."""

from __future__ import annotations

import argparse
import logging
import signal
import sys
from collections.abc import Sequence
from pathlib import Path

from exmor import __version__
from exmor.coordinate_options import ExmorArgumentParser, finite_number

EXIT_INTERRUPTED = 128 + signal.SIGINT  # 130, as shells report Ctrl-C


def _cmd_ports(args: argparse.Namespace) -> int:
    from exmor.khepera.ports import list_ports

    ports = list_ports()
    if not ports:
        print("no serial ports found on this machine")
    for p in ports:
        print(f"{p.device}\t{p.description}\t{p.hardware_id}")
    print("ksim://\tthe built-in Khepera twin (always available)")
    return 0


def _cmd_twin(args: argparse.Namespace) -> int:
    from exmor.clock import WallClock
    from exmor.khepera.twin.device import TwinDevice
    from exmor.khepera.twin.factory import empty_box, make_twin
    from exmor.khepera.twin.pty_server import PtyTwinServer
    from exmor.khepera.twin.world import WorldError, load_world

    try:
        world = load_world(args.world) if args.world else empty_box()
    except (WorldError, OSError) as exc:
        print(f"exmor twin: {exc}", file=sys.stderr)
        return 2
    robot = make_twin(world, seed=args.seed, noise=not args.no_noise)
    device = TwinDevice(robot, baud=args.baud, seed=args.seed)
    server = PtyTwinServer(device, WallClock())
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: server.stop())
    print(server.path, flush=True)
    logging.getLogger(__name__).info(
        "serving the twin of world %r on %s at %d baud; stop with Ctrl-C",
        world.name, server.path, args.baud)
    if args.banner:
        server.send_banner()
    try:
        server.serve_forever()
    finally:
        server.close()
    return 0


def _cmd_gui(args: argparse.Namespace) -> int:
    from exmor.gui.app import main as gui_main  # Qt is loaded only here
    from exmor.gui.arguments import to_argv

    return gui_main(to_argv(args))


def _cmd_replay(args: argparse.Namespace) -> int:
    from exmor.gui.arguments import screenshot_problem

    if args.screenshot is not None and (problem := screenshot_problem(args.screenshot)):
        print(f"exmor replay: {problem}", file=sys.stderr)
        return 2
    from exmor.gui.replay_window import replay_main  # Qt is loaded only here

    return replay_main(args.log, screenshot=args.screenshot, at=args.at)


def add_gui_parser(sub: argparse._SubParsersAction) -> None:
    """`exmor gui`: the window (also what `exmor` alone starts)."""
    from exmor.gui.arguments import add_arguments  # no Qt in there

    p = sub.add_parser("gui", help="open the window (the default when no command is given)",
                       description="Open the ExmoR window, on the twin unless a port is given.")
    add_arguments(p)
    p.set_defaults(func=_cmd_gui)


def add_session_parsers(sub: argparse._SubParsersAction) -> None:
    """`exmor run`, `exmor compare` and `exmor calibrate`."""
    from exmor.session.calibrate_command import add_calibrate_parser
    from exmor.session.compare_command import add_compare_parser
    from exmor.session.run_command import add_run_parser

    add_run_parser(sub)
    add_compare_parser(sub)
    add_calibrate_parser(sub)


def build_parser() -> argparse.ArgumentParser:
    parser = ExmorArgumentParser(
        prog="exmor",
        description="ExmoR: test control algorithms on a Khepera I robot or on its twin. "
                    "Without a command it opens the window (`exmor gui`).",
    )
    parser.add_argument("--version", action="version", version=f"exmor {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log more detail to stderr")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("ports", help="list the serial ports found on this machine")
    p.set_defaults(func=_cmd_ports)

    from exmor.rules.check_command import add_check_parser

    add_check_parser(sub)
    add_session_parsers(sub)

    p = sub.add_parser("twin", help="serve the Khepera twin on a pseudo-terminal")
    p.add_argument("--pty", action="store_true", required=True,
                   help="serve on a new pseudo-terminal; its path is printed first")
    p.add_argument("--world", type=Path, help="world TOML file (default: an empty box)")
    p.add_argument("--seed", type=int, default=0, help="seed of all randomness (default 0)")
    p.add_argument("--baud", type=int, default=9600,
                   help="emulated cable rate for reply timing; 0 answers at once (default 9600)")
    p.add_argument("--no-noise", action="store_true", help="switch wheel and sensor noise off")
    p.add_argument("--banner", action="store_true", help="print the reset banner at start")
    p.set_defaults(func=_cmd_twin)
    add_gui_parser(sub)

    p = sub.add_parser("replay", help="look back at a recorded run (a run log) in a window",
                       description="Open a run log (`exmor run --log`, or the window's runs "
                                   "folder) with a time slider and Play: the pose, the paths, "
                                   "the sensors, the level and rule, and the map as it was.")
    p.add_argument("log", type=Path, help="the run log, a .csv (its .json beside it)")
    p.add_argument("--at", type=finite_number, metavar="SECONDS",
                   help="with --screenshot: the moment to show (default: the end)")
    p.add_argument("--screenshot", type=Path, metavar="FILE.png",
                   help="save the window at --at as a picture and quit")
    p.set_defaults(func=_cmd_replay)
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
            return _cmd_gui(argparse.Namespace())
        return args.func(args)
    except KeyboardInterrupt:  # Ctrl-C where a command has no handler of its own
        print(f"exmor {args.command or 'gui'}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
