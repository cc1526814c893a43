"""The twin's ground truth beside a run: where the robot really is, and how a map scores.

On the twin the session can see what no real robot reports: the true pose, the path it
really drove, the contacts with walls. This observer keeps them in the run's start frame
(the frame of the odometry and the map), so that the result, the log and the window can
set belief beside truth. On a real robot it has nothing to say (every answer is None).
"""

from __future__ import annotations

import math
from typing import Any

from exmor.geometry import Pose, pose_into_frame
from exmor.khepera.twin.robot import SimRobot
from exmor.khepera.twin.wheels import TICK_S
from exmor.path import ThinnedPath

PATH_STEP_MM = 2.0
"""The true path keeps a point each time the robot has moved this far (bounded memory)."""


class GroundTruth:
    """Watches the twin (None: a real robot) from the start of a run to its end."""

    def __init__(self, twin: SimRobot | None) -> None:
        self.twin = twin
        self.path = ThinnedPath(PATH_STEP_MM)  # start frame, bounded
        self.start: tuple[float, float, float] | None = None  # world x, y mm, heading rad
        self.length = 0.0  # mm driven, truly
        self.contacts = 0  # times the body came against a wall or an obstacle
        self.contact_time = 0.0  # s the body was blocked
        self._last: tuple[float, float] | None = None
        self._contacts_before = 0
        self._blocked_before = 0

    @property
    def start_world_pose(self) -> tuple[float, float, float] | None:
        """The twin's true start pose in the world: the start frame's origin. Before the
        run starts it is where the twin stands now (nothing has moved it); None on a real
        robot."""
        if self.start is None and self.twin is not None:
            return self.twin.pose
        return self.start

    def begin(self) -> None:
        """The run starts here: its start frame's origin is the twin's pose now."""
        if self.twin is None:
            return
        self.start = self.twin.pose
        self._last = self.start[:2]
        self._contacts_before = self.twin.contacts
        self._blocked_before = self.twin.collisions

    def observe(self) -> Pose | None:
        """The true pose in the start frame after a tick; also counts the path length and
        the contacts (the twin's, counted on its physics ticks, so that they do not depend
        on how fast the control loop runs)."""
        twin = self.twin
        if twin is None or self.start is None:
            return None
        x, y, heading = twin.pose
        lx, ly = self._last
        self.length += math.hypot(x - lx, y - ly)
        self._last = (x, y)
        self.contacts = twin.contacts - self._contacts_before
        self.contact_time = (twin.collisions - self._blocked_before) * TICK_S
        pose = pose_into_frame((x, y, heading), self.start)
        self.path.add(pose.x, pose.y)
        return pose

    def map_report(self, settings: Any, sink: Any) -> dict:
        """The map's report, scored against the twin's world when there is one."""
        from exmor.session.mapping import map_report

        return map_report(settings, sink, world=self._world(), start_world_pose=self.start,
                          true_path=self.path)

    def coverage(self, sink: Any) -> dict:
        """How much of the reachable free area (and of the obstacles) the map `sink` saw;
        empty without a twin or before the start."""
        from exmor.session.mapping import exploration_coverage

        world = self._world()
        if sink is None or world is None or self.start is None:
            return {}
        return exploration_coverage(sink, world, self.start)

    def _world(self) -> Any:
        return self.twin.world if self.twin is not None else None

