"""The measuring procedure of a calibration profile, for the twin and for a real robot.

Sensor by sensor, as the paper's authors did: for each distance the robot is put in front
of a white wall with that sensor square to it, and the mean of a number of proximity
readings is kept. Who puts the robot there is the caller's business: the program itself
on the twin, the user (guided step by step) on a real robot.
"""

from __future__ import annotations

import datetime
import math
from collections.abc import Callable, Sequence
from typing import Protocol

from exmor.body import SENSOR_COUNT
from exmor.calibration.profile import DEFAULT_ROBOT, MAX_RAW, CalibrationProfile, SensorTable

ReadProximity = Callable[[], Sequence[int]]
"""One N reading: eight values."""

Place = Callable[[int, float], None]
"""Put the robot so that sensor `i` faces the wall squarely `d` mm away."""

Clear = Callable[[], None]
"""Put the robot where no sensor sees anything (to read the noise floor)."""


class ProximityDriver(Protocol):
    """What the measurement needs of a driver (exmor.khepera.driver.Khepera has it)."""

    def stop(self) -> object: ...

    def proximity(self) -> Sequence[int]: ...


def check_distances(distances: Sequence[float]) -> tuple[float, ...]:
    dists = tuple(float(d) for d in distances)
    if not all(math.isfinite(d) for d in dists):
        raise ValueError(f"distances must be finite numbers (mm), got {list(distances)}")
    if len(dists) < 2 or any(b <= a for a, b in zip(dists, dists[1:])) or dists[0] <= 0:
        raise ValueError(f"distances must be at least 2 increasing positive numbers (mm), "
                         f"got {list(distances)}")
    return dists


def measure_profile(read: ReadProximity, place: Place, clear: Clear | None, *, light: str,
                    distances: Sequence[float], samples: int, name: str, how: str,
                    detection_threshold: int | None = None, robot: str = DEFAULT_ROBOT,
                    max_raw: int = MAX_RAW) -> CalibrationProfile:
    """Measure every sensor at every distance; `clear` reads the noise floor first.

    Each point is the mean of `samples` readings rounded to 0.1; each sensor's table is
    then made non-increasing by pooling neighbours that rise (noise can do that). The
    threshold defaults to the highest reading seen with nothing in range. `robot` names
    the model measured and `max_raw` its largest reading, for the profile to record.
    """
    dists = check_distances(distances)
    if samples < 1:
        raise ValueError(f"samples must be at least 1, got {samples}")
    if detection_threshold is None:
        if clear is None:
            raise ValueError("give a detection threshold, or a way to read the noise floor")
        clear()
        detection_threshold = max(max(read()) for _ in range(samples))
    tables = []
    for sensor in range(SENSOR_COUNT):
        means = []
        for distance in dists:
            place(sensor, distance)
            total = sum(read()[sensor] for _ in range(samples))
            means.append(round(total / samples, 1))
        cleaned = [round(v, 1) for v in monotone_non_increasing(means)]
        tables.append(SensorTable(dists, tuple(cleaned)))
    return CalibrationProfile(name, light, tuple(tables), int(detection_threshold), dists[-1],
                              how, robot, max_raw)


def monotone_non_increasing(values: Sequence[float]) -> list[float]:
    """The closest non-increasing sequence in least squares (pool adjacent violators).

    A run that rises is replaced by its mean, so a noisy floor becomes flat instead of
    being rejected; values that already fall are returned unchanged.
    """
    blocks: list[list[float]] = []  # [sum, count]
    for value in values:
        blocks.append([float(value), 1.0])
        while len(blocks) > 1 and (blocks[-1][0] / blocks[-1][1]
                                   > blocks[-2][0] / blocks[-2][1]):
            total, count = blocks.pop()
            blocks[-1][0] += total
            blocks[-1][1] += count
    out: list[float] = []
    for total, count in blocks:
        out += [total / count] * int(count)
    return out


def calibrate(driver: ProximityDriver, place: Place, clear: Clear, *, light: str,
              distances: Sequence[float], samples: int, how: str, robot: str = DEFAULT_ROBOT,
              max_raw: int = MAX_RAW) -> CalibrationProfile:
    """Measure through the driver (the same code path for the twin and the robot) of the
    robot model `robot`, whose readings go up to `max_raw`."""
    driver.stop()
    return measure_profile(driver.proximity, place, clear, light=light, distances=distances,
                           samples=samples, name=f"{how}, {light}",
                           how=f"exmor calibrate {how}, {datetime.date.today().isoformat()}",
                           robot=robot, max_raw=max_raw)
