"""The twin's eight IR sensors: reflected-light proximity (`N`) and ambient light (`O`).

Each sensor sees a cone, sampled by a few rays weighted toward its axis. A ray that hits
a surface at distance d contributes curve(d) x reflectance x cos(incidence); the weighted
sum is scaled by a per-sensor gain. The gains are not tuned by hand: they are computed
once from the cone's response to a white wall 40 mm away, head-on, so that this setup
reproduces the robot's 40 mm readings exactly (for the Khepera I the paper's Table 1, weak
sensor 4 included) for either light condition. The numbers are the robot profile's
(exmor/khepera/infrared_response.py); docs/twin.md explains the curves and what is not
modelled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from exmor.body import SENSOR_COUNT, Body
from exmor.geometry import LocalView, Scene, box_polygon
from exmor.geometry.ray_fan import RayFan
# TABLE_1 (the paper's 40 mm readings) is named from here too, by the IR model's tests.
from exmor.khepera.infrared_response import KHEPERA_I_IR, TABLE_1, InfraredResponse
from exmor.khepera.twin.world import World

CALIBRATION_DISTANCE_MM = 40.0
MAX_READING = 1023
"""The Khepera's largest reading (10 bits); a profile brings its own."""


@dataclass(frozen=True)
class ResponseCurve:
    """Reflected signal against distance for a white wall seen head-on along one ray.

    Log-linear between the table's points (a straight line in log(signal)), linear down
    to zero on the last interval, zero beyond: strictly decreasing while above zero, so
    that a calibration can invert it.
    """

    distances_mm: tuple[float, ...]
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        d, v = self.distances_mm, self.values
        if len(d) != len(v) or len(d) < 3:
            raise ValueError("a response curve needs matching distance and value lists")
        if any(b <= a for a, b in zip(d, d[1:])) or any(b >= a for a, b in zip(v, v[1:])):
            raise ValueError("distances must increase and values strictly decrease")
        if v[-1] != 0 or v[-2] <= 0:
            raise ValueError("the curve must end at zero, after positive values")
        # Precomputed once: the curve is evaluated for every ray of every reading.
        object.__setattr__(self, "_knots", np.array(d[:-1], dtype=float))
        object.__setattr__(self, "_logs", np.log(np.array(v[:-1], dtype=float)))
        object.__setattr__(self, "_last_stretch", (float(d[-2]), float(d[-1])))

    @property
    def range_mm(self) -> float:
        return self.distances_mm[-1]

    def __call__(self, distance: np.ndarray) -> np.ndarray:
        d = np.asarray(distance, dtype=float)
        # log-linear between the knots up to the last positive value, then linear to 0
        # (interp holds its end values beyond the knots: 1 before the last stretch, 0 after)
        tail = np.interp(d, self._last_stretch, (1.0, 0.0))  # type: ignore[attr-defined]
        return np.exp(np.interp(d, self._knots, self._logs)) * tail  # type: ignore[attr-defined]


KHEPERA_I_CURVE = ResponseCurve(KHEPERA_I_IR.curve_mm, KHEPERA_I_IR.curve)
"""Default curve: fits the facts sheet together with Table 1's high 40 mm values.

With 748 at 40 mm (sensor 5, darkness), a curve that rises steeply toward the robot would
saturate the strong sensors already at about 33 mm; the facts say they saturate below
about 10 mm and are useful to 50-60 mm. So the signal rises gently from 40 mm in to
10 mm, steeply below 10 mm (seen by the weaker sensors), and falls fast beyond 40 mm.
"""

STEEP_CURVE = ResponseCurve(
    (0, 5, 10, 20, 30, 40, 50, 60, 70, 80),
    (5.0, 4.0, 3.2, 2.1, 1.45, 1.0, 0.4, 0.08, 0.012, 0.0),
)
"""Alternative: steep near, like the published Khepera II curve; strong sensors then
read 1023 from about 33 mm in."""


@dataclass(frozen=True)
class InfraredSettings:
    """Everything the IR model can be tuned by; the defaults are documented in docs/twin.md."""

    curve: ResponseCurve = KHEPERA_I_CURVE
    rays_per_sensor: int = 7
    cone_half_angle_deg: float = 30.0
    cone_sigma_deg: float = 15.0  # Gaussian weight of a ray by its angle off the axis
    relative_noise: float = KHEPERA_I_IR.relative_noise  # proximity: uniform, +-10 % (Michel)
    noise_floor: int = KHEPERA_I_IR.noise_floor  # with noise, lower values: random 0..floor-1
    ambient_levels: tuple[tuple[str, float], ...] = KHEPERA_I_IR.ambient_levels
    ambient_offsets: tuple[float, ...] = KHEPERA_I_IR.ambient_offsets
    ambient_floor: float = KHEPERA_I_IR.ambient_floor
    table: tuple[tuple[str, tuple[int, ...]], ...] = field(default=KHEPERA_I_IR.at_40mm)
    max_reading: int = MAX_READING  # the largest `N` value
    ambient_max: int = MAX_READING  # the largest `O` value

    def __post_init__(self) -> None:
        if self.rays_per_sensor < 1:
            raise ValueError("a sensor needs at least one ray")
        if len(self.ambient_offsets) != SENSOR_COUNT:
            raise ValueError(f"ambient_offsets needs {SENSOR_COUNT} values")

    def ray_offsets(self) -> np.ndarray:
        """Angles of the rays off the sensor axis, radians."""
        if self.rays_per_sensor == 1:
            return np.zeros(1)
        return np.radians(np.linspace(-self.cone_half_angle_deg, self.cone_half_angle_deg,
                                      self.rays_per_sensor))

    def ray_weights(self) -> np.ndarray:
        """Weights of the rays, summing to one, highest on the axis."""
        sigma = math.radians(self.cone_sigma_deg)
        w = np.exp(-0.5 * (self.ray_offsets() / sigma) ** 2)
        return w / w.sum()


def settings_for(response: InfraredResponse, max_reading: int, ambient_max: int
                 ) -> InfraredSettings:
    """The settings of a robot whose sensors answer as `response` says (the cone stays
    the twin's); the Khepera I's equal `InfraredSettings()`."""
    return InfraredSettings(
        curve=ResponseCurve(response.curve_mm, response.curve),
        relative_noise=response.relative_noise, noise_floor=response.noise_floor,
        ambient_levels=response.ambient_levels, ambient_offsets=response.ambient_offsets,
        ambient_floor=response.ambient_floor, table=response.at_40mm,
        max_reading=max_reading, ambient_max=ambient_max)


def cone_response(settings: InfraredSettings, distances: np.ndarray, cosines: np.ndarray,
                  reflectances: np.ndarray) -> np.ndarray:
    """Weighted sum over each sensor's rays; inputs are (sensors * rays,) arrays."""
    per_ray = settings.curve(distances) * cosines * reflectances
    return per_ray.reshape(-1, settings.rays_per_sensor) @ settings.ray_weights()


@lru_cache(maxsize=None)
def flat_wall_response(settings: InfraredSettings) -> float:
    """The cone's response to a white wall at 40 mm, head-on, from the mount point.

    Computed by the same ray casting the sensors use, so the gains derived from it
    reproduce Table 1 exactly: floating-point rounding stays far below half a count.
    """
    d = CALIBRATION_DISTANCE_MM
    scene = Scene([box_polygon(d, -100 * d, 10 * d, 200 * d)])
    offsets = settings.ray_offsets()
    origins = np.zeros((offsets.size, 2))
    directions = np.column_stack([np.cos(offsets), np.sin(offsets)])
    hits = scene.cast_rays(origins, directions)
    return float(cone_response(settings, hits.distance, hits.cosine, np.ones(offsets.size))[0])


LOCAL_SLACK_MM = 40.0
"""Rays are cast against the shapes near the robot only, refreshed after it moved this far."""


DARK_MARGIN_MM = 1.0
"""Beyond the curve's range by this much, a pose's rays are known to see nothing without
casting them (far above the rounding of a ray's hit distance)."""


class InfraredModel:
    """The eight sensors of one body in one world (its shapes, surfaces and light)."""

    def __init__(self, body: Body, world: World, settings: InfraredSettings = InfraredSettings()
                 ) -> None:
        table = dict(settings.table)
        light = world.light
        if light not in table:
            raise ValueError(f"no 40 mm readings for light {light!r}; known: {', '.join(table)}")
        self.body = body
        self.world = world
        self.light = light
        self.settings = settings
        self._reflectances = world.reflectances
        farthest_mount = max(math.hypot(s.x, s.y) for s in body.sensors)
        self._view = LocalView(world.geometry,
                               reach=farthest_mount + settings.curve.range_mm + LOCAL_SLACK_MM,
                               slack=LOCAL_SLACK_MM)
        self._dark_beyond = farthest_mount + settings.curve.range_mm + DARK_MARGIN_MM
        self.gains = np.asarray(table[light], dtype=float) / flat_wall_response(settings)
        levels = dict(settings.ambient_levels)
        self._ambient = np.asarray(settings.ambient_offsets, dtype=float) + levels[light]
        self._ambient_list = self._ambient.tolist()
        offsets = settings.ray_offsets()
        rays = settings.rays_per_sensor
        mount = np.array([[s.x, s.y] for s in body.sensors])
        angles = (np.array([s.direction for s in body.sensors])[:, None] + offsets[None, :])
        # Robot-frame ray origins and unit directions, sensor after sensor.
        self._fan = RayFan(np.repeat(mount[:, 0], rays), np.repeat(mount[:, 1], rays),
                           np.cos(angles).ravel(), np.sin(angles).ravel(),
                           weights=self._reflectances)
        self._weights = settings.ray_weights()

    def reflected(self, pose: tuple[float, float, float]) -> np.ndarray:
        """Noise-free proximity values (floats, not yet clipped) at a pose (x, y, rad)."""
        if self._dark(pose):
            return np.zeros(SENSOR_COUNT)
        return self._cast(pose)

    def _dark(self, pose: tuple[float, float, float]) -> bool:
        """No ray can meet a surface within the curve's range: every term is an exact 0."""
        return self._view.free_distance(pose[0], pose[1]) >= self._dark_beyond

    def _cast(self, pose: tuple[float, float, float]) -> np.ndarray:
        x, y, _ = pose
        distance, surface = self._fan.cast_weighted(self._view.around(x, y), pose)
        # A ray that hit nothing has infinite distance, so its curve value is 0 whatever
        # surface term it carries.
        per_ray = self.settings.curve(distance) * surface
        return self.gains * (per_ray.reshape(SENSOR_COUNT, -1) @ self._weights)

    def proximity(self, pose: tuple[float, float, float],
                  rng: np.random.Generator | None = None) -> tuple[int, ...]:
        """What `N` answers. Without a generator: exact and deterministic."""
        # Eight values are too few for numpy to pay: the rest is plain Python floats, the
        # same IEEE operations in the same order as array arithmetic would do.
        dark = self._dark(pose)
        high = self.settings.max_reading
        if rng is None:
            return _DARK if dark else tuple(_count(v, 0, high) for v in self._cast(pose).tolist())
        # One draw for both: the first eight scale the values, the last eight pick the
        # random value (0..floor-1) that replaces a reading below the noise floor.
        u = rng.random(2 * SENSOR_COUNT).tolist()
        noise = self.settings.relative_noise
        floor = self.settings.noise_floor
        round_down = math.floor
        if dark:  # every value 0, so every reading lies below the noise floor
            return tuple([round_down(r * floor) for r in u[SENSOR_COUNT:]])
        values = self._cast(pose).tolist()
        counts = []
        for k, v in enumerate(values):
            # _count written out: a reading is the nearest count, within 0..high
            c = int(min(max(round_down(v * (1.0 + noise * (2.0 * u[k] - 1.0)) + 0.5), 0), high))
            counts.append(c if c >= floor else round_down(u[SENSOR_COUNT + k] * floor))
        return tuple(counts)

    def ambient(self, rng: np.random.Generator | None = None,
                relative_noise: float = 0.0) -> tuple[int, ...]:
        """What `O` answers: a level per light condition plus small per-sensor offsets."""
        low, high = self.settings.ambient_floor, self.settings.ambient_max
        if rng is None or relative_noise <= 0:
            return tuple(_count(v, low, high) for v in self._ambient.tolist())
        u = rng.random(SENSOR_COUNT).tolist()
        round_down = math.floor
        # _count written out, as in `proximity`
        return tuple([int(min(max(round_down(v * (1.0 + relative_noise * (2.0 * r - 1.0)) + 0.5),
                                  low), high))
                      for v, r in zip(self._ambient_list, u)])


_DARK = (0,) * SENSOR_COUNT


def _count(value: float, low: float, high: int) -> int:
    """A reading: the nearest count (halves up), within low..high."""
    return int(min(max(math.floor(value + 0.5), low), high))
