"""`exmor twin --pty`: the twin on a pseudo-terminal, for programs that open a serial
device (another tool, a terminal emulator) rather than a `ksim://` URL."""

from __future__ import annotations

import argparse
import logging
import signal
import sys

from exmor.commands import SUMMARIES
from exmor.coordinate_options import whole_number
from exmor.file_options import file_name
from exmor.khepera.profiles import DEFAULT_ROBOT, PROFILES


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("twin", help=SUMMARIES["twin"])
    p.add_argument("--pty", action="store_true", required=True,
                   help="serve on a new pseudo-terminal; its path is printed first")
    p.add_argument("--world", type=file_name, help="world TOML file (default: an empty box)")
    p.add_argument("--robot", choices=tuple(PROFILES), default=DEFAULT_ROBOT,
                   help="the robot the twin is: khepera1 (default), khepera2 or epuck; its "
                        "commands, units, body and sensors (docs/robots.md)")
    p.add_argument("--seed", type=whole_number(0, "a seed"), default=0,
                   help="seed of all randomness (default 0)")
    p.add_argument("--baud", type=whole_number(1, "a baud rate"), default=None,
                   help="emulated cable rate for reply timing; 0 answers at once (default: "
                        "the robot's, 9600 on a Khepera, 115200 on an e-puck)")
    p.add_argument("--no-noise", action="store_true", help="switch wheel and sensor noise off")
    p.add_argument("--banner", action="store_true", help="print the reset banner at start")
    p.set_defaults(func=twin_command)


def twin_command(args: argparse.Namespace) -> int:
    from exmor.clock import WallClock
    from exmor.khepera.twin.device import TwinDevice
    from exmor.khepera.twin.factory import empty_box, make_twin
    from exmor.khepera.twin.pty_server import PtyTwinServer
    from exmor.khepera.twin.world_file import WorldError, load_world

    try:
        world = load_world(args.world) if args.world else empty_box()
    except (WorldError, OSError) as exc:
        print(f"exmor twin: {exc}", file=sys.stderr)
        return 2
    profile = PROFILES[args.robot]
    robot = make_twin(world, seed=args.seed, noise=not args.no_noise, profile=profile)
    device = TwinDevice(robot, baud=args.baud, seed=args.seed)  # None: the robot's rate
    server = PtyTwinServer(device, WallClock())
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: server.stop())
    print(server.path, flush=True)
    logging.getLogger(__name__).info(
        "serving the %s twin of world %r on %s at %d baud; stop with Ctrl-C",
        profile.title, world.name, server.path, device.baud)
    if args.banner:
        server.send_banner()
    try:
        server.serve_forever()
    finally:
        server.close()
    return 0
