"""A travelled path kept with bounded memory, however long the run.

The session keeps the twin's true path (for the map's scores), the window the odometry path
(for drawing) and the map sink its own (for export). Each keeps a point whenever the
position moved `step` mm since the last one; when the path grows past `limit` points it
drops every other point and doubles its step, so an hour or a day of driving costs at most
`limit` points and the path stays within `step` of where the robot went.
"""

from __future__ import annotations

import math

DEFAULT_LIMIT = 20_000


class ThinnedPath(list):
    """A list of (x, y) points in mm (it is a list, for readers); add points with `add`."""

    def __init__(self, step: float, limit: int = DEFAULT_LIMIT) -> None:
        super().__init__()
        if not (math.isfinite(step) and step > 0):
            raise ValueError(f"the path's step must be a positive number of mm, got {step}")
        if limit < 4:
            raise ValueError(f"the path's limit must be at least 4 points, got {limit}")
        self.step = float(step)
        self.limit = int(limit)
        self.halvings = 0

    def add(self, x: float, y: float) -> bool:
        """Keep (x, y) if it is `step` from the last point kept; True when it was kept."""
        if self:
            last_x, last_y = self[-1]
            if math.hypot(x - last_x, y - last_y) < self.step:
                return False
        self.append((x, y))
        if len(self) > self.limit:
            last = self[-1]
            self[:] = self[::2]
            if self[-1] != last:
                self.append(last)
            self.step *= 2
            self.halvings += 1
        return True
