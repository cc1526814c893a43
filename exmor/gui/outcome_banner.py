"""A bar above the map that says how the last run ended, until the next run starts.

A student starts a run, turns to the notebook, and looks back at a robot standing still:
did it reach the goal, run out of time, give up? The status bar's messages come and go and
have little room; this bar keeps the whole sentence (the core's words, e.g. "the goal was
reached by the odometry; truly 193 mm off, after pushing 3.5 s") with the run's time and
ticks, coloured by what it means, until the next run starts or the user dismisses it.
"""

from __future__ import annotations

from PySide6.QtWidgets import QWidget

from exmor.gui.notice_bar import NoticeBar, escape_html
from exmor.gui.runner import Snapshot
from exmor.session.records import Outcome, RunResult
from exmor.session.report import TRULY_THERE_MM

COLOURS = {  # background, border
    "good": ("#e4f3e0", "#6aa55e"),
    "warn": ("#fff3c4", "#c8a640"),
    "bad": ("#fde2e2", "#d08080"),  # a failed controller or level (a lost link: its own bar)
    "info": ("#eceff3", "#9aa3ad"),
}
MARKS = {"good": "✓", "warn": "⚠", "bad": "✗", "info": "■"}


def outcome_kind(result: RunResult) -> str:
    """good (done what was asked), warn (ended, but not as asked), bad (failed), info."""
    outcome = result.outcome
    if outcome is Outcome.GOAL_REACHED:
        error = result.goal_error
        truly_off = error is not None and error["distance"] > TRULY_THERE_MM
        return "warn" if truly_off else "good"
    if outcome in (Outcome.EXPLORED, Outcome.LOOP_CLOSED):
        return "good"
    if outcome is Outcome.ERROR:
        return "bad"
    if outcome is Outcome.TIME_LIMIT:
        return "warn"
    exploration = result.extra.get("exploration")
    if exploration is not None and not exploration.get("complete"):
        return "warn"  # the exploration gave up
    return "info"  # stopped by the user, interrupted


def outcome_text(result: RunResult) -> str:
    """The bar's words (HTML): the sentence whole, then the run's time and ticks."""
    words = result.message[:1].upper() + result.message[1:]
    return (f"<b>{MARKS[outcome_kind(result)]} Run ended: {escape_html(words)}</b> "
            f"({result.sim_time:.1f} s, {result.ticks} ticks)")


class OutcomeBanner(NoticeBar):
    """Hidden while no run has ended; `show_snapshot` every frame."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__("outcome-banner", *COLOURS["info"], parent=parent)
        self.dismiss.setToolTip("hide this until the next run ends")
        self.dismiss.clicked.connect(self._dismiss)
        self.kind: str | None = None
        self._shown: RunResult | None = None
        self._dismissed: RunResult | None = None

    def show_snapshot(self, snap: Snapshot | None) -> None:
        result = snap.result if snap is not None else None
        if result is None or result.link_failed:  # none yet; or the link's bar says it
            self._shown = self._dismissed = None
            self.hide()
            return
        if result is self._dismissed:
            return
        if result is not self._shown:
            self._shown = result
            self.kind = outcome_kind(result)
            self.colour(*COLOURS[self.kind])
            self.text.setText(outcome_text(result))
        self.show()

    def _dismiss(self) -> None:
        self._dismissed = self._shown
        self.hide()
