"""Making a twin: the one place that knows the twin's default noise and built-in box.

The command line, `ksim://` URLs, a run's link and calibration all build their twin here,
so the same seed and the same switches give the same noise streams whoever asks.
"""

from __future__ import annotations

from exmor.body import Body
from exmor.khepera.profiles import KHEPERA_1, RobotProfile
from exmor.khepera.twin.robot import SimRobot
from exmor.khepera.twin.world import World
from exmor.khepera.twin.world_file import parse_world

WHEEL_NOISE = 0.05
"""Wheel slip, standard deviation as a fraction of the distance each wheel travels."""

AMBIENT_NOISE = 0.05
"""Ambient light noise, standard deviation as a fraction of the reading."""

BUILTIN_BOX = "<built-in empty box>"
"""The name (as messages and run logs give it) of the world used when none is chosen."""

EMPTY_BOX_TOML = """
name = "empty box"
width = 600
height = 450
light = "darkness"
start = { x = 60, y = 60, heading = 90 }
"""


def empty_box() -> World:
    """The world a twin gets when no world is chosen."""
    return parse_world(EMPTY_BOX_TOML, source=BUILTIN_BOX)


def make_twin(world: World, body: Body | None = None, *, seed: int = 0, noise: bool = True,
              wheel_noise: float | None = None, ambient_noise: float | None = None,
              profile: RobotProfile = KHEPERA_1) -> SimRobot:
    """A twin of the robot `profile` describes in `world`; `noise` False switches every
    kind of noise off. `body` replaces the profile's (calibration measures other bodies).

    With noise on, `wheel_noise` and `ambient_noise` replace the defaults (calibration
    keeps only the IR noise: its robot is placed, never driven, under a steady light).
    """
    if not noise:
        wheel, ambient = 0.0, 0.0
    else:
        wheel = WHEEL_NOISE if wheel_noise is None else wheel_noise
        ambient = AMBIENT_NOISE if ambient_noise is None else ambient_noise
    return SimRobot(world, body, seed=seed, wheel_noise=wheel, ir_noise=noise,
                    ambient_noise=ambient, profile=profile)

