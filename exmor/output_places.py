"""Where a command writes: every output checked before the work starts.

A run that drives a robot for a minute and only then finds that it cannot write its map,
its bundle or its report has lost the experiment. So each command lists its outputs (the
option, the path, and any file derived from it, such as a run log's JSON sidecar) and
`check_places` answers before anything moves, in words naming the option and the path: a
folder in the way, a folder that cannot be written, a device where a file would be
replaced, a file of another kind where a run log would be written (`--log goal.rules`),
or two outputs that are one file (`--log out.json`, whose sidecar is out.json).

A missing parent folder is no problem: every output creates its folders when it is
written (`make_parent`, also done by `exmor.atomic`), as `--log` always did, so every
option behaves alike. The checks are real attempts, not permission bits (which say yes to
root on a read-only disk): a probe file is created in the folder and removed again.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from exmor.file_kinds import FileKind, describe_content

_LOOK_BYTES = 65536
"""How much of a file's start (and end) is read to tell its kind."""


def holds_earlier_output(path: Path) -> bool:
    """Whether `path` is a regular file with something in it: an earlier run's output,
    which a run that ends before its first tick (a wrong baud rate) must leave as it was."""
    try:
        info = path.stat()
    except OSError:
        return False
    return stat.S_ISREG(info.st_mode) and info.st_size > 0


class OutputPlaceError(ValueError):
    """An output that cannot be written where it was asked for; the message names the
    option and the path."""


@dataclass(frozen=True)
class OutputPlace:
    """One file (or folder) a command will write.

    `option` and `given` are what the user typed (`--log`, `runs/a.csv`); `path` is the
    file itself, which for a derived file (`role`, e.g. "JSON sidecar") is not `given`.
    A `streamed` file is opened and written in place (a run log row by row), so a device
    such as /dev/null will do; any other file is replaced whole (exmor.atomic), which must
    never swap a device for a plain file. A `folder` output is a folder the command fills.
    A file of a `kind` (exmor.file_kinds) replaces only a file that is empty or of that
    kind: a name whose suffix says nothing (`--log goal.rules`, typed for
    `--goal-controller`; `calibrate --out options.toml`) or a file another program made
    (`--map-out map.pgm` over a ROS map) must not cost a student the rule file, nor a
    teacher the class's options.
    """

    option: str
    given: Path
    path: Path | None = None
    role: str = ""
    streamed: bool = False
    folder: bool = False
    kind: FileKind | None = None

    @property
    def target(self) -> Path:
        return self.path if self.path is not None else self.given

    def label(self) -> str:
        """How messages name it: `--log a.csv`, or `--log a.csv (its JSON sidecar a.json)`."""
        text = f"{self.option} {self.given}"
        if self.role:
            text += f" (its {self.role} {self.target})"
        return text


def derived(place: OutputPlace, path: Path, role: str,
            kind: FileKind | None = None) -> OutputPlace:
    """A file written beside `place` because of it (a sidecar, a summary, a .yaml)."""
    return OutputPlace(place.option, place.given, path, role, streamed=place.streamed,
                       kind=kind)


def check_places(places: Iterable[OutputPlace]) -> None:
    """Raise OutputPlaceError for the first output that cannot be written, or for two
    outputs that are the same file; nothing is created or changed."""
    seen: list[tuple[object, OutputPlace]] = []
    for place in places:
        problem = place_problem(place)
        if problem:
            raise OutputPlaceError(f"{place.label()}: {problem}")
        key = _identity(place.target)
        for other_key, other in seen:
            if key == other_key:
                raise OutputPlaceError(_collision(other, place))
        seen.append((key, place))


def place_problem(place: OutputPlace) -> str | None:
    """Why `place` cannot be written, or None."""
    target = place.target
    if str(place.given) == "-":
        return ("'-' is not standard output here: give a file name "
                "(for a file called '-', its full path)")
    try:
        info = target.stat()
    except (FileNotFoundError, NotADirectoryError):  # not there yet, or under a file
        info = None
    except OSError as exc:
        return f"cannot be reached: {exc.strerror or exc}"
    if place.folder:
        if info is not None and not stat.S_ISDIR(info.st_mode):
            return "is a file, not a folder"
        return _folder_problem(target if info is not None else _nearest_folder(target))
    if info is not None:
        if stat.S_ISDIR(info.st_mode):
            return "is a folder, not a file"
        if not stat.S_ISREG(info.st_mode):
            if not place.streamed:
                return "is not a plain file (a device or a pipe): it would be replaced"
            return _device_problem(target)
        if place.streamed and not _can_open_for_writing(target):
            return "is read-only"
        if place.kind is not None:
            problem = _other_content(target, place.kind)
            if problem:
                return problem
    return _folder_problem(_nearest_folder(target))


def _other_content(target: Path, kind: FileKind) -> str | None:
    """Why an existing plain file is not one of `kind`, which may replace it, or None."""
    try:
        with open(target, "rb") as file:
            head = file.read(_LOOK_BYTES)
            tail = b""
            if len(head) == _LOOK_BYTES:
                file.seek(max(_LOOK_BYTES, os.fstat(file.fileno()).st_size - _LOOK_BYTES))
                tail = file.read(_LOOK_BYTES)
    except OSError as exc:
        return f"cannot be read to see what it holds: {exc.strerror or exc}"
    if not head.strip() or kind.recognises(head, tail):
        return None
    article = "an" if kind.name[0].lower() in "aeiou" else "a"
    return (f"is not {article} {kind.name} ({describe_content(head)}) and would be replaced: "
            "give another name, or delete the file first")


def make_parent(path: str | os.PathLike[str]) -> None:
    """Create the folders `path` is to be written in (OSError when that fails)."""
    parent = Path(path).parent
    if str(parent):
        parent.mkdir(parents=True, exist_ok=True)


def _nearest_folder(target: Path) -> Path:
    """The folder `target` will be written in, or the nearest one above it that exists
    (the folders between are created)."""
    folder = target.parent if str(target.parent) else Path(".")
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    return folder


def _folder_problem(folder: Path) -> str | None:
    if not folder.is_dir():
        return f"{folder} is a file, not a folder"
    try:
        fd, probe = tempfile.mkstemp(prefix=".exmor-probe-", dir=folder)
    except OSError as exc:
        reason = {errno.EROFS: "is on a read-only disk", errno.EACCES: "cannot be written",
                  errno.EPERM: "cannot be written", errno.ENOSPC: "is on a full disk"}
        return f"the folder {folder} {reason.get(exc.errno, f'cannot be written ({exc.strerror})')}"
    os.close(fd)
    os.unlink(probe)
    return None


def _device_problem(target: Path) -> str | None:
    try:  # non-blocking, so a pipe nobody reads is refused instead of waited on
        fd = os.open(target, os.O_WRONLY | os.O_NONBLOCK)
    except OSError as exc:
        return f"cannot be written: {exc.strerror or exc}"
    os.close(fd)
    return None


def _can_open_for_writing(target: Path) -> bool:
    try:
        fd = os.open(target, os.O_WRONLY | os.O_APPEND)
    except OSError:
        return False
    os.close(fd)
    return True


def _identity(path: Path) -> object:
    """What makes two names one file: the same device and inode for a file that exists
    (a hard link, a symbolic link), else the same absolute name with links resolved."""
    try:
        info = path.stat()
        return (info.st_dev, info.st_ino)
    except OSError:
        pass
    folder = Path(os.path.realpath(path.parent if str(path.parent) else "."))
    return os.path.normcase(str(folder / path.name))


def _collision(first: OutputPlace, second: OutputPlace) -> str:
    if first.option == second.option and first.given == second.given:
        if not first.role:
            what = f"its {second.role} would be {second.target} itself"
        else:
            what = f"its {first.role} and its {second.role} would be one file, {second.target}"
        hint = " (name a run log .csv)" if first.option == "--log" else ""
        return (f"{first.option} {first.given}: {what}, one overwriting the other; choose "
                f"another name{hint}")
    return (f"{first.label()} and {second.label()} are the same file: one would overwrite "
            "the other; choose different names")
