"""A bar above the map that says, in plain words, that the robot is stuck.

A robot pushing against a vertex while its odometry runs on looks busy; the student should
read at once that it is stuck, where, and which rules take turns. While a stall lasts the
bar says so (the core's words, e.g. "stuck at the triangle (obstacle[2]) for 12 s: goal rule
2 and avoid rule 2 alternate"); after the run it lists every stall the run had.
"""

from __future__ import annotations

from PySide6.QtWidgets import QWidget

from exmor.gui.notice_bar import NoticeBar, escape_html
from exmor.gui.runner import Snapshot

MAX_LISTED = 5
"""After a run, at most this many stalls are listed (the run log has them all)."""


def stall_text(snap: Snapshot | None) -> str | None:
    """What the bar says for a snapshot (HTML), or None: nothing to say."""
    if snap is None:
        return None
    record = snap.record
    if snap.result is None:
        if record is None or record.stall is None:
            return None
        hint = ""
        if record.fired and record.fired.startswith("escape"):
            hint = "<br>The goal level escapes: it follows the obstacle's outline."
        words = record.stall[:1].upper() + record.stall[1:]
        return f"<b>⚠ {escape_html(words)}</b>{hint}"
    stalls = snap.result.extra.get("stalls") or []
    if not stalls:
        return None
    count = len(stalls)
    lines = [f"<b>This run was stuck {count} time{'s' * (count != 1)}:</b>"]
    for stall in stalls[:MAX_LISTED]:
        lines.append(f"at {stall['start']:.1f} s, {escape_html(stall['text'])}")
    if count > MAX_LISTED:
        lines.append(f"… and {count - MAX_LISTED} more (the run log lists them all)")
    return "<br>".join(lines)


class StallBanner(NoticeBar):
    """Hidden while the robot gets on; `show_snapshot` every frame."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__("stall-banner", "#fff3c4", "#c8a640", parent=parent)
        self.dismiss.setToolTip("hide this until the robot is stuck again")
        self.dismiss.clicked.connect(self._dismiss)
        self._dismissed: str | None = None  # the first line the user dismissed

    def show_snapshot(self, snap: Snapshot | None) -> None:
        text = stall_text(snap)
        if text is None:
            self._dismissed = None
            self.hide()
            return
        key = _key(text)
        if key == self._dismissed:
            return
        self.text.setText(text)
        self.show()

    def _dismiss(self) -> None:
        self._dismissed = _key(self.text.text())
        self.hide()


def _key(text: str) -> str:
    """What stays the same while one stall lasts (not its growing duration)."""
    first = text.split("<br>")[0]
    return first.split(" for ")[0]
