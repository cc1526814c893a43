"""Measuring calibration profiles on the twin, the way the paper's authors did on the robot.

One long white wall; for each sensor in turn and each distance, the robot is placed so
that this sensor's axis meets the wall at right angles, `distance` mm from the sensor's
mount point, and the mean of a number of readings is kept. The shipped profiles in
exmor/data/calibration/ (one folder per robot model besides the Khepera I's) are made by
`write_shipped_profiles()` (docs/calibration.md).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

from exmor.body import Body
from exmor.calibration.measure import check_distances, measure_profile
from exmor.calibration.profile import BUILTIN_LIGHTS, CalibrationProfile
from exmor.calibration.profile_file import builtin_path, save_profile
from exmor.khepera.driver import Khepera
from exmor.khepera.profiles import KHEPERA_1, PROFILES, RobotProfile, robot_profile
from exmor.khepera.twin.factory import make_twin
from exmor.khepera.twin.port import open_twin_port
from exmor.khepera.twin.robot import SimRobot
from exmor.khepera.twin.world import LIGHT_CONDITIONS, Obstacle, World

DEFAULT_DISTANCES: tuple[float, ...] = tuple(float(d) for d in range(5, 75, 5))
"""5 to 70 mm: a sensor's mount point can come within 2.5 mm of a wall (mount 25 mm from
the centre, body radius 27.5 mm), and the twin's IR reaches about 75 mm."""



def distances_for(robot: RobotProfile | Body) -> tuple[float, ...]:
    """The usual distances (5..70 mm) from the first at which every sensor can face the
    wall with the body clear of it: a sensor's mount lies `radius - (its reach along its
    axis)` behind the body's edge (about 4.3 mm on a Khepera I, 8.5 mm on a Khepera II)."""
    body = robot if isinstance(robot, Body) else robot.body
    behind = max(body.radius - (s.x * math.cos(s.direction) + s.y * math.sin(s.direction))
                 for s in body.sensors)
    return tuple(d for d in DEFAULT_DISTANCES if d > behind)


SHIPPED_SAMPLES = 100
SHIPPED_SEED = 1
"""The shipped profiles average 100 noisy readings per point: with the twin's +-10 %
noise the mean is then good to about 0.6 %, under a millimetre on the flat part."""

WALL_FACE_Y = 695.0
"""The lower face of the calibration wall (from (100, 700) to (900, 700), 10 mm thick)."""

MEASURING_X = 500.0
"""Where along the wall each sensor's axis meets it: 400 mm from either end."""

FAR_AWAY = (500.0, 300.0, math.pi / 2)
"""A pose from which no sensor sees anything: the noise floor is read here."""


def calibration_world(light: str) -> World:
    """A 1 m x 1 m arena with one long white wall across it."""
    if light not in LIGHT_CONDITIONS:
        raise ValueError(f"the twin knows the lights {', '.join(LIGHT_CONDITIONS)}, "
                         f"not {light!r}")
    wall = Obstacle.wall((100.0, WALL_FACE_Y + 5.0), (900.0, WALL_FACE_Y + 5.0), 10.0)
    return World(f"calibration wall, {light}", 1000.0, 1000.0, light, FAR_AWAY, (wall,))


def calibration_twin(light: str, *, seed: int = 0, noise: bool = True,
                     body: Body | None = None, robot: RobotProfile = KHEPERA_1) -> SimRobot:
    """A twin of `robot` before the calibration wall with only its IR noise: the robot is
    placed, never driven, and the light stays steady, so wheel and ambient noise are off.
    `body` replaces the model's."""
    return make_twin(calibration_world(light), body, seed=seed, noise=noise, wheel_noise=0.0,
                     ambient_noise=0.0, profile=robot)


def twin_driver(light: str, *, seed: int = 0, noise: bool = True,
                robot: RobotProfile = KHEPERA_1) -> tuple[Khepera, SimRobot]:
    """The driver on a calibration twin of `robot` (measured through the link, as a robot
    is), and the twin, which the program places itself."""
    twin = calibration_twin(light, seed=seed, noise=noise, robot=robot)
    baud = 38400 if 38400 in robot.baud_rates else robot.default_baud
    return Khepera(open_twin_port(twin, baudrate=baud, timeout=0.5), profile=robot), twin


def facing_pose(sensor: int, distance: float, body: Body = KHEPERA_1.body, *,
                wall_y: float = WALL_FACE_Y, x: float = MEASURING_X
                ) -> tuple[float, float, float]:
    """Robot pose (x, y mm, heading rad) putting `sensor` square to the wall y = wall_y.

    The sensor then points straight up (+y) from (x, wall_y - distance).
    """
    pose = body.sensors[sensor]
    heading = math.pi / 2 - pose.direction
    c, s = math.cos(heading), math.sin(heading)
    centre_x = x - (c * pose.x - s * pose.y)
    centre_y = wall_y - distance - (s * pose.x + c * pose.y)
    return centre_x, centre_y, heading


def measure_on_twin(light: str, distances: Sequence[float] | None = None, *,
                    samples: int = 20, seed: int = 0, noise: bool = True,
                    detection_threshold: int | None = None,
                    body: Body | None = None, robot: RobotProfile | str = KHEPERA_1
                    ) -> CalibrationProfile:
    """A profile measured sensor by sensor in front of a white wall, on the twin of
    `robot` (with `body` in place of the model's, when given), at `distances` (default:
    `distances_for(robot)`, 5..70 mm on a Khepera I).

    The program places the robot itself (`facing_pose`). One reading per point when
    `noise` is off: they would all be equal.
    """
    robot = robot_profile(robot) if isinstance(robot, str) else robot
    distances = distances_for(robot) if distances is None else distances
    check_distances(distances)
    body = robot.body if body is None else body
    twin = calibration_twin(light, seed=seed, noise=noise, body=body, robot=robot)
    model = "" if robot is KHEPERA_1 else f", robot={robot.name!r}"
    return measure_profile(
        twin.proximity, twin_placer(twin, body), lambda: twin.place(*FAR_AWAY),
        light=light, distances=distances, samples=samples if noise else 1,
        name=f"twin, {light}" + ("" if robot is KHEPERA_1 else f", {robot.title}"),
        detection_threshold=detection_threshold, robot=robot.name,
        max_raw=robot.proximity_max,
        how=f"on the twin: measure_on_twin({light!r}, samples={samples}, seed={seed}, "
            f"noise={noise}{model})")


def twin_placer(robot: SimRobot, body: Body | None = None):
    """Placing a twin robot in front of the calibration wall, with a clear error."""
    body = robot.body if body is None else body

    def place(sensor: int, distance: float) -> None:
        pose = facing_pose(sensor, distance, body)
        try:
            robot.place(*pose)
        except ValueError:
            if pose[1] < body.radius:  # behind the arena's far wall, not into the near one
                raise ValueError(f"sensor {sensor} cannot get {distance:g} mm from the wall: "
                                 f"the calibration arena is {WALL_FACE_Y:g} mm deep; give "
                                 "distances within the sensors' reach") from None
            raise ValueError(f"sensor {sensor} cannot get {distance:g} mm from the wall: "
                             "the body would touch it; start the distances farther out"
                             ) from None

    return place


def shipped_profile(light: str, robot: RobotProfile = KHEPERA_1) -> CalibrationProfile:
    """The measurement that the profile shipped for `light` on `robot` holds
    (deterministic)."""
    return measure_on_twin(light, distances_for(robot), samples=SHIPPED_SAMPLES,
                           seed=SHIPPED_SEED, noise=True, robot=robot)


def write_shipped_profiles(folder: str | Path | None = None,
                           robots: Sequence[RobotProfile] = tuple(PROFILES.values())
                           ) -> list[Path]:
    """Measure and write darkness.toml and daylight.toml for each robot model (default:
    into the package; the Khepera I's at the top, the others in folders of their names)."""
    package = Path(__file__).resolve().parents[1]
    target = Path(folder) if folder is not None else package
    written = []
    for robot in robots:
        for light in BUILTIN_LIGHTS:
            parts = builtin_path(light, robot.name)
            path = target.joinpath(*(parts if folder is None else parts[2:]))
            path.parent.mkdir(parents=True, exist_ok=True)
            save_profile(path, shipped_profile(light, robot))
            written.append(path)
    return written
