"""Robot profiles: one data description per robot model the link can drive.

A profile holds what differs between models and nothing else: the serial settings, the
wheel units (encoder step, speed unit, speed limit), the body (size, wheel base, where the
eight IR sensors sit), the range of its sensor values and the IR response the twin's
sensors follow. The twin builds its physics from
a profile; everything above the link sees a robot only through these numbers (mm, mm/s,
radians). Where each figure comes from is in docs/robots.md.

`khepera1` is the default. `khepera2` speaks the Khepera I's protocol; its figures differ.
`epuck` speaks GCtronic's ASCII sercom: other letters (`Verbs` says which does what),
speeds in motor steps per second, 12-bit sensor values, and its sensors numbered from the
front right, which `sensor_order` maps to ExmoR's order (0 = left 90°, clockwise).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from exmor.body import KHEPERA_I, SENSOR_COUNT, Body, SensorPose
from exmor.khepera import epuck_protocol
from exmor.khepera.infrared_response import EPUCK_IR, KHEPERA_I_IR, InfraredResponse
from exmor.khepera.protocol import KHEPERA, CommandTable
from exmor.units import ACCEL_UNIT_MM_S2, KHEPERA_BAUD_RATES, KHEPERA_I_UNITS, WheelUnits


@dataclass(frozen=True)
class Verbs:
    """Which command letter does what on one robot; None: this robot cannot do it."""

    set_speed: str = "D"
    read_speed: str = "E"
    read_counters: str = "H"
    set_counters: str = "G"
    version: str = "B"
    proximity: str = "N"
    ambient: str = "O"
    led: str = "L"
    move_to: str | None = "C"
    set_profile: str | None = "J"
    motion_status: str | None = "K"
    speed_pid: str | None = "A"
    position_pid: str | None = "F"
    analog: str | None = "I"


KHEPERA_VERBS = Verbs()
EPUCK_VERBS = Verbs(read_counters="Q", set_counters="P", version="V", move_to=None,
                    set_profile=None, motion_status=None, speed_pid=None, position_pid=None,
                    analog=None)


@dataclass(frozen=True)
class RobotProfile:
    """One robot model, as the link, the twin and the session need it."""

    name: str  # as --robot and the options file spell it
    title: str  # as people write it
    units: WheelUnits
    body: Body
    baud_rates: tuple[int, ...]
    default_baud: int
    stop_bits: int  # 8 data bits, no parity, then these
    proximity_max: int  # largest N value
    ambient_max: int  # largest O value
    commands: CommandTable = KHEPERA
    verbs: Verbs = KHEPERA_VERBS
    banner_marker: bytes = b"BIOS"  # in a line in place of a reply: the robot restarted
    sensor_order: tuple[int, ...] = tuple(range(SENSOR_COUNT))  # reply field of each sensor
    counter_modulus: int | None = None  # the counters wrap at this (None: they never do)
    infrared: InfraredResponse = KHEPERA_I_IR  # how the twin's IR sensors answer
    host_baud_matters: bool = True  # False: Bluetooth or USB, whatever rate the host sets
    leds: tuple[str, ...] = ("LED 0", "LED 1")  # the LEDs a program can switch, by number
    control_cycle: float = 0.0  # s, the session's tick when loop.period is 0; 0: link-bound

    def __post_init__(self) -> None:
        if self.default_baud not in self.baud_rates:
            raise ValueError(f"{self.name}: default baud {self.default_baud} is not one of "
                             f"{self.baud_rates}")
        if sorted(self.sensor_order) != list(range(SENSOR_COUNT)):
            raise ValueError(f"{self.name}: sensor_order must number each sensor once")

    def in_sensor_order(self, values: tuple) -> tuple:
        """Reply fields (the robot's numbering) in ExmoR's sensor order (body.sensors')."""
        order = self.sensor_order
        return values if order == _IDENTITY else tuple(values[i] for i in order)

    def in_reply_order(self, values: tuple) -> tuple:
        """ExmoR's sensor order back in the robot's numbering (what the twin replies)."""
        order = self.sensor_order
        if order == _IDENTITY:
            return values
        out = [0] * SENSOR_COUNT
        for k, i in enumerate(order):
            out[i] = values[k]
        return tuple(out)


_IDENTITY = tuple(range(SENSOR_COUNT))


def _sensors(ring_mm: float, mounts_deg: tuple[float, ...],
             directions_deg: tuple[float, ...]) -> tuple[SensorPose, ...]:
    """Sensor poses on a ring of `ring_mm` around the centre (x ahead, y left)."""
    assert len(mounts_deg) == len(directions_deg) == SENSOR_COUNT
    return tuple(SensorPose(ring_mm * math.cos(math.radians(m)),
                            ring_mm * math.sin(math.radians(m)), math.radians(d))
                 for m, d in zip(mounts_deg, directions_deg))


KHEPERA_1 = RobotProfile(
    name="khepera1", title="Khepera I", units=KHEPERA_I_UNITS, body=KHEPERA_I,
    baud_rates=KHEPERA_BAUD_RATES, default_baud=9600, stop_bits=2,
    proximity_max=1023, ambient_max=1023)

KHEPERA_2 = RobotProfile(
    name="khepera2", title="Khepera II",
    units=WheelUnits(mm_per_pulse=0.08, pulses_per_second_per_unit=100.0,
                     max_speed_units=127, accel_unit_mm_s2=ACCEL_UNIT_MM_S2),
    body=Body(radius=35.0, wheel_base=52.0, sensor_radius=30.0,
              sensors=_sensors(30.0, (62, 44, 14, -14, -44, -62, -166, 166),
                               (90, 45, 10, -10, -45, -90, -170, 170))),
    baud_rates=(*KHEPERA_BAUD_RATES, 57600, 115200), default_baud=9600, stop_bits=2,
    proximity_max=1023, ambient_max=1023)

def _poses(table: tuple[tuple[float, float, float], ...]) -> tuple[SensorPose, ...]:
    """Sensor poses from (x mm, y mm, direction degrees) rows."""
    return tuple(SensorPose(x, y, math.radians(d)) for x, y, d in table)


EPUCK = RobotProfile(
    name="epuck", title="e-puck",
    # 1000 steps turn a 41 mm wheel once; ExmoR keeps to the e-puck1's 1000 steps/s.
    units=WheelUnits(mm_per_pulse=math.pi * 41.0 / 1000.0, pulses_per_second_per_unit=1.0,
                     max_speed_units=1000, accel_unit_mm_s2=None),
    # Sensors in ExmoR's order (left 90° first, clockwise): the e-puck's ps5, ps6, ps7,
    # ps0, ps1, ps2, ps3, ps4, at Webots' model's positions and directions.
    body=Body(radius=35.5, wheel_base=53.0, sensor_radius=33.5,
              sensors=_poses(((0, 31, 90), (22, 25, 45.8), (30, 10, 17.1), (30, -10, -17.2),
                              (22, -25, -45.9), (0, -31, -90), (-30, -15, -151.5),
                              (-30, 15, 151.2)))),
    baud_rates=(115200,), default_baud=115200, stop_bits=1,
    proximity_max=4095, ambient_max=4095, commands=epuck_protocol.EPUCK, verbs=EPUCK_VERBS,
    banner_marker=epuck_protocol.BANNER_MARKER, sensor_order=(5, 6, 7, 0, 1, 2, 3, 4),
    counter_modulus=2**16, infrared=EPUCK_IR, host_baud_matters=False,
    leds=(*(f"ring LED {i}" for i in range(8)), "body LED", "front LED"),
    # Its link allows an 8 ms cycle, a tenth of a Khepera's at 9600 baud, for which the
    # shipped rules, stall windows and escapes were written; at 30 ms the e-puck reaches
    # and explores as much (docs/robots.md) in a quarter of the twin's wall time.
    control_cycle=0.03)

PROFILES: dict[str, RobotProfile] = {p.name: p for p in (KHEPERA_1, KHEPERA_2, EPUCK)}
"""Every profile, by name."""

DEFAULT_ROBOT = KHEPERA_1.name


def robot_profile(name: str) -> RobotProfile:
    """The profile called `name`; ValueError naming the known ones otherwise."""
    profile = PROFILES.get(name.strip().lower()) if isinstance(name, str) else None
    if profile is None:
        raise ValueError(f"unknown robot {name!r}; known: {', '.join(PROFILES)}")
    return profile
