"""Where the window keeps the logs of its runs, so that every run can still be saved.

Each session the window builds streams its log to a fresh file in the runs folder (the CSV
grows on disk, not in memory); File > Save run log copies it to a name the user picks.
The folder keeps the newest `KEEP` runs and deletes older ones, so it never fills the disk.
"""

from __future__ import annotations

from collections.abc import Mapping
from datetime import datetime
from pathlib import Path

from exmor.session.runlog import sectors_path
from exmor.session.user_dirs import exmor_dir

KEEP = 50
"""How many runs the folder keeps (a CSV with its JSON sidecar and, for an exploration, its
sector log)."""


def default_runs_dir(*, environ: Mapping[str, str] | None = None,
                     windows: bool | None = None) -> Path:
    """$XDG_STATE_HOME/exmor/runs, else ~/.local/state/exmor/runs; %LOCALAPPDATA% on
    Windows."""
    return exmor_dir("LOCALAPPDATA", ("AppData", "Local"), "XDG_STATE_HOME", (".local", "state"),
                     environ=environ, windows=windows) / "runs"


def new_log_path(folder: Path, now: datetime | None = None) -> Path:
    """A name for the next run's log that no earlier run used (run-YYYYmmdd-HHMMSS.csv)."""
    stamp = (now or datetime.now()).strftime("%Y%m%d-%H%M%S")
    path = folder / f"run-{stamp}.csv"
    n = 1
    while path.exists() or path.with_suffix(".json").exists():
        n += 1
        path = folder / f"run-{stamp}-{n}.csv"
    return path


def prune(folder: Path, keep: int = KEEP) -> list[Path]:
    """Delete all but the newest `keep` runs (by modification time); returns what went.
    Files that cannot be deleted are left alone."""
    if not folder.is_dir():
        return []
    logs = sorted(folder.glob("run-*.csv"), key=lambda p: p.stat().st_mtime, reverse=True)
    gone = []
    for log in logs[keep:]:
        for path in (log, log.with_suffix(".json"), sectors_path(log)):
            try:
                path.unlink()
                gone.append(path)
            except FileNotFoundError:
                pass
            except OSError:
                continue
    return gone
