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
from exmor.khepera.twin.port import DEFAULT_WORLD_TOML, TwinPort
from exmor.khepera.twin.robot import SimRobot
from exmor.khepera.twin.world import World, load_world, parse_world
from exmor.session.options import Options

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


def builtin_world() -> World:
    return parse_world(DEFAULT_WORLD_TOML, source="<built-in empty box>")


def _driver(port, options: Options) -> Khepera:
    link = options.link
    return Khepera(port, timeout=link.timeout, retries=link.retries,
                   terminator=TERMINATORS[link.terminator])


def open_twin(world: World | Path | None = None, *, seed: int = 0, ideal: bool = False,
              options: Options, clock: Clock | None = None) -> Link:
    """The twin in `world` (a World, a file, or None for the built-in empty box).

    `ideal` switches every kind of noise off. The clock defaults to simulated time.
    """
    if world is None:
        world = builtin_world()
    elif not isinstance(world, World):
        world = load_world(world)
    noise = 0.0 if ideal else 0.05
    twin = SimRobot(world, seed=seed, wheel_noise=noise, ir_noise=not ideal,
                    ambient_noise=noise)
    clock = clock or SimClock()
    port = TwinPort(None, clock=clock, robot=twin, baudrate=options.link.baud,
                    timeout=options.link.timeout)
    port.port = "ksim://"
    port.open()
    return Link(_driver(port, options), clock, twin, f"twin: {world.name} (seed {seed})")


def open_target(target: str, *, options: Options) -> Link:
    """A real robot on a device path, or any URL (a `ksim://` URL gives the twin)."""
    port = open_port(target, baud=options.link.baud, timeout=options.link.timeout)
    if isinstance(port, TwinPort):
        return Link(_driver(port, options), port.clock, port.robot, f"twin: {target}")
    return Link(_driver(port, options), WallClock(), None, f"{target} at {options.link.baud} baud")
