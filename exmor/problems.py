"""The error of a user's file that has several things wrong at once."""

from __future__ import annotations

from collections.abc import Sequence


class FileProblems(ValueError):
    """Every problem of one file, each a positioned message (FILE:LINE:COL: ...)."""

    def __init__(self, problems: Sequence[str]) -> None:
        self.problems: tuple[str, ...] = tuple(problems)
        super().__init__("\n".join(self.problems))
