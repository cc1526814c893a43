"""`SimRobot`: the twin's physics, in the robot's own units.

The device side (bytes in, bytes out) calls these methods for the commands it receives,
so this class speaks the units of the robot its profile describes: encoder pulses or
motor steps, the robot's speed unit, its sensors' range. All randomness comes from one
seeded generator; nothing is drawn when noise is switched off.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from exmor.body import Body
from exmor.khepera.profiles import KHEPERA_1, RobotProfile
from exmor.khepera.twin.infrared import InfraredModel, InfraredSettings, settings_for
from exmor.khepera.twin.motion import DifferentialDrive
from exmor.khepera.twin.world import World
from exmor.units import WheelUnits

DEFAULT_SPEED_PID = (3800, 800, 100)
DEFAULT_POSITION_PID = (3000, 20, 4000)
ANALOG_CHANNELS = 16
ANALOG_DEFAULT = 512
"""What `I` answers on every channel unless set in `analog_values`: the twin has no
battery or extension sensors, so a steady mid-scale value stands in for them."""


@lru_cache(maxsize=None)
def profile_ir_settings(profile: RobotProfile) -> InfraredSettings:
    """The IR settings of a robot model (built once: the gains are cached per settings)."""
    return settings_for(profile.infrared, profile.proximity_max, profile.ambient_max)


class SimRobot:
    """A robot in a World: motors, encoders, IR sensors, LEDs, in physics time. Its profile
    (a Khepera I by default) gives the body, the wheel units, the IR response and the LEDs;
    `body`, `units` and `ir_settings` replace the profile's.

    The generator seeded by `seed` is split into two streams, one for the wheels and one
    for the sensors, so the true path for a seed does not depend on how often a program
    reads its sensors.
    """

    def __init__(self, world: World, body: Body | None = None, *, seed: int | None = 0,
                 wheel_noise: float = 0.05, ir_noise: bool = True, ambient_noise: float = 0.05,
                 ir_settings: InfraredSettings | None = None, units: WheelUnits | None = None,
                 profile: RobotProfile = KHEPERA_1) -> None:
        if ambient_noise < 0:
            raise ValueError(f"ambient_noise must be >= 0, got {ambient_noise}")
        body = profile.body if body is None else body
        units = profile.units if units is None else units
        if ir_settings is None:
            ir_settings = profile_ir_settings(profile)
        self.profile = profile
        self.world = world
        self.body = body
        self.rng = np.random.default_rng(seed)
        motion_rng, sensor_rng = self.rng.spawn(2)
        self._sensor_rng = sensor_rng
        self.ir_noise = bool(ir_noise)
        self.ambient_noise = float(ambient_noise)
        x, y, heading = world.start_pose
        overlap = world.body_overlap(x, y, body.radius)
        if overlap is not None:
            raise ValueError(f"world {world.name!r}: the start ({x:g}, {y:g}) overlaps {overlap}")
        self.units = units
        self._drive = DifferentialDrive(body, world.geometry, (x, y, heading),
                                        rng=motion_rng, wheel_noise=wheel_noise, units=units)
        self._infrared = InfraredModel(body, world, ir_settings)
        self.speed_pid = DEFAULT_SPEED_PID
        self.position_pid = DEFAULT_POSITION_PID
        self.analog_values: dict[int, int] = {}
        self._leds = [False] * len(profile.leds)

    # --- time ---------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """Physics time, s, starting at 0."""
        return self._drive.time

    def advance_to(self, t: float) -> None:
        """Run the physics up to time t (s); ValueError if t lies in the past."""
        self._drive.advance_to(t)

    # --- motors -------------------------------------------------------------------------

    def set_speed(self, left: int, right: int) -> None:
        """Speed mode in the robot's speed units (a Khepera's pulses per 10 ms, an e-puck's
        steps per second), clamped to its limit, reached at once."""
        self._drive.set_speed(left, right)

    def set_position_target(self, left: int, right: int) -> None:
        """C: position mode to absolute counter values, following the J profile
        (ValueError on a robot without position mode)."""
        self._drive.set_position_target(left, right)

    def set_profile(self, max_left: int, acc_left: int, max_right: int, acc_right: int) -> None:
        """J: max speed (pulses/10 ms) and acceleration (3.125 mm/s^2 units) per wheel."""
        self._drive.set_profile(max_left, acc_left, max_right, acc_right)

    def set_speed_pid(self, kp: int, ki: int, kd: int) -> None:
        """A: stored and reported; the twin's speed loop is ideal."""
        self.speed_pid = (kp, ki, kd)

    def set_position_pid(self, kp: int, ki: int, kd: int) -> None:
        """F: stored and reported; the position profile is followed exactly."""
        self.position_pid = (kp, ki, kd)

    def set_counters(self, left: int, right: int) -> None:
        """Preset the counters (a position-mode target stays in counter coordinates)."""
        self._drive.set_counters(left, right)

    def counters(self) -> tuple[int, int]:
        """The wheels' own rotation in whole pulses or steps (nearest, halves upward)."""
        return self._drive.counters()

    def speeds(self) -> tuple[int, int]:
        """The wheels' current (commanded, clamped, noise-free) speeds, in speed units."""
        return self._drive.speeds()

    def motion_status(self) -> tuple[int, int, int, int, int, int]:
        """K: per wheel, left then right: on target (0/1), mode (0 position, 1 speed), error.

        Position mode: on target once the wheel stands on its target, error = target -
        counter in pulses. Speed mode: the ideal loop is always on target, error 0.
        """
        return self._drive.motion_status()

    # --- sensors ------------------------------------------------------------------------

    def proximity(self) -> tuple[int, ...]:
        """N: eight reflected-light values (0..the profile's proximity_max) at the current
        pose, in ExmoR's sensor order."""
        return self._infrared.proximity(self._drive.pose,
                                        self._sensor_rng if self.ir_noise else None)

    def ambient(self) -> tuple[int, ...]:
        """O: eight ambient light values (a Khepera's about 500 in darkness), in ExmoR's
        sensor order."""
        rng = self._sensor_rng if self.ambient_noise > 0 else None
        return self._infrared.ambient(rng, self.ambient_noise)

    def analog(self, channel: int) -> int:
        """I: a steady value per channel (`analog_values`, else ANALOG_DEFAULT)."""
        if not 0 <= channel < ANALOG_CHANNELS:
            raise ValueError(f"analog channel must be 0..{ANALOG_CHANNELS - 1}, got {channel}")
        return int(self.analog_values.get(channel, ANALOG_DEFAULT))

    # --- LEDs ---------------------------------------------------------------------------

    def set_led(self, led: int, action: int) -> None:
        """An LED (`profile.leds` names them: a Khepera's 0 and 1); action 0 off, 1 on,
        2 toggle."""
        if not 0 <= led < len(self._leds):
            raise ValueError(f"LED must be 0..{len(self._leds) - 1}, got {led}")
        if action not in (0, 1, 2):
            raise ValueError(f"LED action must be 0 (off), 1 (on) or 2 (toggle), got {action}")
        self._leds[led] = (not self._leds[led]) if action == 2 else bool(action)

    @property
    def leds(self) -> tuple[bool, ...]:
        """Each LED's state, in the order `profile.leds` names them."""
        return tuple(self._leds)

    # --- ground truth -------------------------------------------------------------------

    @property
    def pose(self) -> tuple[float, float, float]:
        """TRUE pose: x mm, y mm, heading rad counter-clockwise from +x, in (-pi, pi]."""
        return self._drive.pose

    def place(self, x: float, y: float, heading: float) -> None:
        """Teleport (for calibration runs; heading rad); ValueError if the body would
        overlap."""
        overlap = self.world.body_overlap(x, y, self.body.radius)
        if overlap is not None:
            raise ValueError(f"cannot place the robot at ({x:g}, {y:g}): it would overlap "
                             f"{overlap}")
        self._drive.place(x, y, heading)

    @property
    def collisions(self) -> int:
        """How many physics ticks (10 ms) the body was blocked by an obstacle or wall."""
        return self._drive.collisions

    @property
    def contacts(self) -> int:
        """How many times the body came against something: runs of blocked ticks, of
        whatever control cycle (motion.CONTACT_GAP_TICKS)."""
        return self._drive.contacts

    @property
    def in_contact(self) -> bool:
        """Whether the last step of motion was blocked."""
        return self._drive.in_contact
