"""The part of a scene near a moving body, kept small so its many queries stay cheap."""

from __future__ import annotations

from exmor.geometry.clearance_grid import clearance_grid
from exmor.geometry.scene import Scene


class LocalView:
    """The part of a scene around a moving point, rebuilt only after it moved `slack`.

    A robot asks the same questions about the same few nearby shapes thousands of times;
    answering them against those shapes alone keeps the arrays small. The scene that
    `around(x, y)` returns answers exactly, for a point p at distance e from (x, y), every
    question about distances below `trusted` - e, where `trusted` = reach - slack.
    """

    def __init__(self, scene: Scene, reach: float, slack: float) -> None:
        if not 0 < slack < reach:
            raise ValueError("need 0 < slack < reach")
        self.scene = scene
        self.reach = float(reach)
        self.slack = float(slack)
        self.trusted = self.reach - self.slack
        self._centre: tuple[float, float] | None = None
        self._local: Scene = scene
        self._free: float | None = None  # clearance at the centre, up to reach
        self._grid = clearance_grid(scene)

    def around(self, x: float, y: float) -> Scene:
        c = self._centre
        if c is None or (x - c[0]) ** 2 + (y - c[1]) ** 2 > self.slack**2:
            self._local = self.scene.near(x, y, self.reach)
            self._centre = (x, y)
            self._free = None
        return self._local

    def free_distance(self, x: float, y: float) -> float:
        """A lower bound on the distance from (x, y) to the nearest solid, without asking
        the scene: on open floor the scene's clearance grid tells, nearer things the
        clearance at the view's centre, known once per rebuild (nothing nearer than
        `reach` to the centre was left out of the view)."""
        floor = self._grid.floor(x, y)
        if floor >= self.trusted:  # as much as the view could tell: no need to move it
            return floor
        self.around(x, y)
        cx, cy = self._centre  # type: ignore[misc]
        if self._free is None:
            self._free = min(float(self._local.clearance(cx, cy)[0][0]), self.reach)
        return max(floor, self._free - ((x - cx) ** 2 + (y - cy) ** 2) ** 0.5)
