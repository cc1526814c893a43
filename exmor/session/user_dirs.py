"""Where ExmoR keeps a user's files: the XDG base directories, %APPDATA% on Windows.

One place for the rule (an XDG variable counts only when it is an absolute path, as the
specification says), which the options file and the run folder both follow.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path


def exmor_dir(windows_variable: str, windows_default: tuple[str, ...], xdg_variable: str,
              xdg_default: tuple[str, ...], *, environ: Mapping[str, str] | None = None,
              windows: bool | None = None) -> Path:
    """The `exmor` folder in `$xdg_variable` (else `~/xdg_default...`), or on Windows in
    `%windows_variable%` (else `~/windows_default...`)."""
    env = os.environ if environ is None else environ
    on_windows = os.name == "nt" if windows is None else windows
    if on_windows:
        base = env.get(windows_variable) or str(Path.home().joinpath(*windows_default))
        return Path(base) / "exmor"
    xdg = env.get(xdg_variable, "")
    base_path = Path(xdg) if xdg and os.path.isabs(xdg) else Path.home().joinpath(*xdg_default)
    return base_path / "exmor"
