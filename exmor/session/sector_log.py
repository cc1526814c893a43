"""The exploration's pictures into the run's sector log: a line whenever the picture
changed, not one a tick (replay reads them back by time)."""

from __future__ import annotations

from exmor.behaviours.abilities import Pictured
from exmor.session.runlog import RunLog


class SectorLog:
    """Remembers the picture last logged, so an unchanged one is not written again."""

    def __init__(self) -> None:
        self._logged_picture: object = None  # the exploration picture last logged

    def write(self, runlog: RunLog, level: Pictured | None, now: float) -> None:
        """The exploration's picture into the sector log, when it changed this tick."""
        if level is None:
            return
        key = level.picture_key()
        if key != self._logged_picture:
            self._logged_picture = key
            runlog.write_exploration(now, level.picture())
