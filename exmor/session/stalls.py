"""The session's record of stalls: the detector fed each tick, and where each stall was.

The detector (exmor.behaviours.stall) sees only what a real robot gives; this module adds
the place in words. On the twin that is the obstacle nearest the true pose, named by its
shape ("the triangle (obstacle[2])"); on a robot nothing is known of the arena, so it is
the odometry position ("x 46, y -166 mm (odometry)").
"""

from __future__ import annotations

import dataclasses
import logging
from typing import Any

from exmor.behaviours.percept import Goal, Pose
from exmor.behaviours.stall import Sample, Stall, StallDetector, StallSettings
from exmor.geometry import from_frame
from exmor.session.records import TickRecord

log = logging.getLogger(__name__)  # `exmor compare` quiets it: its trials report stalls

SHAPE_WORDS = {"box": "box", "circle": "circle", "wall": "wall"}
POLYGON_WORDS = {3: "triangle", 4: "quadrilateral", 5: "pentagon", 6: "hexagon"}


def obstacle_words(world: Any, index: int) -> str:
    """'the triangle (obstacle[2])', 'the box (obstacle[0])' or 'the arena wall'."""
    if not 0 <= index < len(world.obstacles):
        return "the arena wall"
    obstacle = world.obstacles[index]
    if obstacle.shape == "polygon":
        word = POLYGON_WORDS.get(len(obstacle.params["points"]), "polygon")
    else:
        word = SHAPE_WORDS.get(obstacle.shape, obstacle.shape)
    return f"the {word} (obstacle[{index}])"


def odometry_words(pose: Pose) -> str:
    return f"x {pose.x:.0f}, y {pose.y:.0f} mm (odometry)"


class StallRecorder:
    """Feeds the detector from the tick records and names where each stall happened."""

    def __init__(self, *, world: Any = None, start_world_pose: tuple[float, float, float]
                 | None = None, settings: StallSettings | None = None) -> None:
        self.detector = StallDetector(settings)
        self.world = world
        self.start = start_world_pose  # the twin's true start pose (world frame), or None

    @property
    def stalls(self) -> list[Stall]:
        return self.detector.stalls

    @property
    def current(self) -> Stall | None:
        return self.detector.current

    def observe(self, record: TickRecord, target: Goal | None) -> Stall | None:
        """One tick; returns the stall that starts on it, with its place filled in."""
        sample = Sample(record.time, record.pose, record.command, record.level, record.fired,
                        target)
        stall = self.detector.observe(sample)
        if stall is not None:
            stall.true_pose = record.true_pose
            stall.where = self._where(record)
        return stall

    def watch(self, record: TickRecord, target: Goal | None) -> TickRecord:
        """Feed the detector (`target`: progress is getting nearer it); while a stall lasts
        the record says so in words, and its start is logged."""
        started = self.observe(record, target)
        if started is not None:
            log.info("stall at t=%.1f s: %s", record.time, started.describe())
        current = self.current
        if current is None:
            return record
        return dataclasses.replace(record, stall=current.describe(record.time))

    def finish(self, now: float) -> list[dict]:
        """End a stall that still lasts; the stalls as JSON, for the result."""
        self.detector.finish(now)
        return [stall.to_json() for stall in self.stalls]

    def _where(self, record: TickRecord) -> str:
        true = record.true_pose
        if self.world is None or self.start is None or true is None:
            return odometry_words(record.pose)
        wx, wy = from_frame(true.x, true.y, self.start)
        _, index = self.world.geometry.clearance(wx, wy)
        return obstacle_words(self.world, int(index[0]))
