"""Opening the robot for a run: the twin in a world, or a real Khepera on a port.

A run needs a driver, the clock its time is measured in, and, on the twin only, the
simulated robot for ground truth (true pose, contacts, the arena).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from exmor.clock import Clock, SimClock, WallClock
from exmor.khepera.driver import Khepera
from exmor.khepera.ports import open_port
from exmor.khepera.twin.factory import BUILTIN_BOX, empty_box, make_twin
from exmor.khepera.twin.port import TwinPort, open_twin_port
from exmor.khepera.twin.robot import SimRobot
from exmor.khepera.twin.world import World
from exmor.khepera.twin.world_file import load_world, parse_world
from exmor.session.options import Options
from exmor.session.robot_choice import twin_url

TERMINATORS = {"LF": b"\n", "CR": b"\r", "CRLF": b"\r\n"}


@dataclass
class Link:
    robot: Khepera
    clock: Clock
    twin: SimRobot | None  # ground truth, on the twin only
    description: str  # for logs and the status bar

    @property
    def world(self) -> World | None:
        return self.twin.world if self.twin is not None else None

    def close(self) -> None:
        """Stop the motors (if the link allows) and close the port."""
        self.robot.close()


BUILTIN_OPEN_ARENA = "<built-in open arena>"

OPEN_ARENA_TOML = """
name = "open arena"
width = 1400
height = 1400
light = "darkness"
start = { x = 700, y = 700, heading = 90 }
"""
"""The goal exercise's arena: the robot starts in the middle, 700 mm from every wall, so a
goal up to about 470 mm away in any direction is reached on a straight line with the
body more than 100 mm from every wall, and the avoid level stays silent (the IR sensors
see about 60 mm)."""


def builtin_name(level: str | None) -> str:
    """The name (as run logs record it) of the world a twin run of `level` gets when no
    world is chosen: the open arena for the goal level, the empty box for the others."""
    return BUILTIN_OPEN_ARENA if level == "goal" else BUILTIN_BOX


def builtin_world(level: str | None = None) -> World:
    """The world a twin run of `level` gets when no world is chosen (see builtin_name)."""
    if builtin_name(level) == BUILTIN_BOX:
        return empty_box()
    return parse_world(OPEN_ARENA_TOML, source=BUILTIN_OPEN_ARENA)


def _driver(port, options: Options) -> Khepera:
    link = options.link
    return Khepera(port, timeout=link.timeout, retries=link.retries,
                   terminator=TERMINATORS[link.terminator], profile=options.robot.profile)


def open_twin(world: World | Path | None = None, *, seed: int = 0, ideal: bool = False,
              options: Options, clock: Clock | None = None, level: str | None = None) -> Link:
    """The twin in `world` (a World, a file, or None for the built-in world of `level`).

    `ideal` switches every kind of noise off. The clock defaults to simulated time.
    """
    if world is None:
        world = builtin_world(level)
    elif not isinstance(world, World):
        world = load_world(world)
    twin = make_twin(world, seed=seed, noise=not ideal, profile=options.robot.profile)
    clock = clock or SimClock()
    port = open_twin_port(twin, clock=clock, baudrate=options.baud(),
                          timeout=options.link.timeout)
    title = options.robot.profile.title
    return Link(_driver(port, options), clock, twin, f"{title} twin: {world.name} (seed {seed})")


def open_target(target: str, *, options: Options) -> Link:
    """A real robot on a device path, or any URL (a `ksim://` URL gives the twin of the
    options' robot; CannotOpen when it names another)."""
    title = options.robot.profile.title
    port = open_port(twin_url(target, options.robot.profile), baud=options.baud(),
                     timeout=options.link.timeout, stop_bits=options.robot.profile.stop_bits)
    if isinstance(port, TwinPort):
        return Link(_driver(port, options), port.clock, port.robot, f"{title} twin: {target}")
    return Link(_driver(port, options), WallClock(), None,
                f"{title} on {target} at {options.baud()} baud")
