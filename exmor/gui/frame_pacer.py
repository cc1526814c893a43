"""How often the window draws: a budget for the GUI thread's share of the processor.

Every painter call and every widget update holds Python's GIL, which the control loop on
its worker thread needs for each tick. When the loop is paced (the robot's cable, or the
twin at 1x, 2x, 10x) it mostly sleeps and the window can draw 30 frames a second at no
cost to it. When the twin runs as fast as it can, each millisecond the GUI thread holds
the GIL is a millisecond the loop stands still, so the window then draws only as often as
keeps its measured cost within `budget` of the time. Text panels change too fast to read
at 30 Hz anyway; they are refreshed at most `text_interval_s` apart.

No Qt here: the window feeds it measured costs and asks for intervals.
"""

from __future__ import annotations

from dataclasses import dataclass

FRAME_S = 0.033
"""The usual frame interval: about 30 frames a second."""

FREE_RUN_FRAME_S = 0.33
"""While the loop runs free, at most three frames a second. The twin then runs about a
hundred times faster than real time, so a frame shows half a minute of the run either way,
and each frame holds the GIL the loop needs (a frame with paths, cones and panels costs
about 8 ms of the GUI thread here)."""

SLOWEST_FRAME_S = 0.5
"""Never fewer than two frames a second, however costly a frame."""

FREE_RUN_BUDGET = 0.025
"""The share of wall time the window may spend drawing while the loop runs free."""

FREE_RUN_MAP_S = 2.0
"""While the loop runs free, the map's picture is taken every two seconds (taking it is the
loop thread's work, and drawing a new one is the dearest frame)."""

TEXT_INTERVAL_S = 0.1
"""Tables and labels are refreshed at most ten times a second."""


@dataclass
class FramePacer:
    """Keeps a smoothed cost per frame and turns it into the next frame interval."""

    frame_s: float = FRAME_S
    free_run_frame_s: float = FREE_RUN_FRAME_S
    slowest_s: float = SLOWEST_FRAME_S
    budget: float = FREE_RUN_BUDGET
    text_interval_s: float = TEXT_INTERVAL_S
    cost_s: float = 0.0  # smoothed processor time of one frame
    _last_text: float = float("-inf")

    def record(self, cost_s: float) -> None:
        """One frame's processor time (drawing and widget updates)."""
        if cost_s < 0:
            return
        self.cost_s = cost_s if self.cost_s == 0.0 else 0.8 * self.cost_s + 0.2 * cost_s

    def interval(self, free_running: bool) -> float:
        """Seconds until the next frame."""
        if not free_running:
            return self.frame_s
        return min(max(self.free_run_frame_s, self.cost_s / self.budget), self.slowest_s)

    def map_interval(self, free_running: bool, paced_s: float) -> float:
        """Seconds between two pictures of the map (`paced_s` while the loop is paced)."""
        return max(paced_s, FREE_RUN_MAP_S) if free_running else paced_s

    def text_due(self, now: float, *, force: bool = False) -> bool:
        """Whether the text panels should be refreshed at `now` (seconds, any origin)."""
        if force or now - self._last_text >= self.text_interval_s:
            self._last_text = now
            return True
        return False
