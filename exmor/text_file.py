"""Reading a text file a user wrote: UTF-8, with or without the BOM Windows editors put first.

Every file a student or teacher edits (rules, fuzzy controllers, worlds, options, named
values, calibration profiles) is read here, so that a file saved by Notepad with a BOM
reads the same everywhere, and a file saved in another encoding (Latin-1 umlauts in a
comment) gets the same message everywhere, with the line and column of the first byte
that is not UTF-8, counted as an editor counts them. A file that begins with a UTF-16 BOM
is read as UTF-16: Notepad's "Unicode" writes it, and so does Windows PowerShell 5's `>`
(`exmor check --format a.rules > b.rules`); the BOM says so beyond doubt.
"""

from __future__ import annotations

import codecs
import errno
import os
import re
import stat
from pathlib import Path

BOM = codecs.BOM_UTF8
UTF16_BOMS = {codecs.BOM_UTF16_LE: "utf-16-le", codecs.BOM_UTF16_BE: "utf-16-be"}


class NotUtf8Error(ValueError):
    """A file's bytes are not UTF-8: where the first bad byte is, and which byte it is."""

    def __init__(self, line: int, column: int, byte: int, encoding: str = "UTF-8",
                 hint: str = "save it as plain UTF-8 text") -> None:
        self.line, self.column, self.byte, self.encoding = line, column, byte, encoding
        self.hint = hint
        super().__init__(self.reason)

    @property
    def reason(self) -> str:
        return f"the file is not {self.encoding} text (byte 0x{self.byte:02X} cannot be read)"


    def message(self, source: str) -> str:
        """One line naming the file and the place, for readers that report lines."""
        return f"{source}:{self.line}:{self.column}: {self.reason}: {self.hint}"


def decode_text(data: bytes) -> str:
    """The text of a file's bytes, without a leading BOM and with a lone CR read as a line
    end; NotUtf8Error where they are not UTF-8 (or not UTF-16, after its BOM), line and
    column 1-based, the column in characters, a BOM not counted."""
    encoding = next((name for bom, name in UTF16_BOMS.items() if data.startswith(bom)), None)
    if encoding is not None:
        body = data[2:]
    else:
        encoding = "utf-8"
        body = data[len(BOM):] if data.startswith(BOM) else data
    try:
        text = body.decode(encoding)
    except UnicodeDecodeError as exc:
        before = _LONE_CR.sub("\n", body[: exc.start].decode(encoding, errors="replace"))
        line_start = before.rfind("\n") + 1
        raise NotUtf8Error(before.count("\n") + 1, len(before) - line_start + 1,
                           body[exc.start], "UTF-16" if encoding != "utf-8" else "UTF-8",
                           _save_as_text(data)) from None
    # A lone CR ends a line as the classic Mac wrote them, and as editors still show them;
    # read as one line, a rule file was "no rules" and TOML an illegal character.
    return _LONE_CR.sub("\n", text) if "\r" in text else text


_LONE_CR = re.compile(r"\r(?!\n)")


def _save_as_text(data: bytes) -> str:
    """What to do with a file that is not text, by what it is: rules written in a word
    processor are a zip (a .docx, an .odt) or a PDF, not text with an odd letter."""
    for signature, what in ((b"PK\x03\x04", "a zip archive, as a Word or LibreOffice "
                                             "document is"), (b"%PDF", "a PDF document")):
        if data.startswith(signature):
            return f"it is {what}: copy its text into a plain-text editor and save it as UTF-8"
    return "save it as plain UTF-8 text"


def unread_reason(path: str | os.PathLike[str], exc: OSError) -> str:
    """Why the file at `path` could not be read, in words; for a file that is not there but
    has a twin ending in .txt (Notepad adds it, and Windows hides it), where it is."""
    reason = exc.strerror or str(exc)
    if isinstance(exc, FileNotFoundError) and Path(path).is_symlink():
        return f"it is a link to {os.readlink(path)}, which is not there"
    if isinstance(exc, FileNotFoundError):
        padded = Path(f"{os.fspath(path)}.txt")
        if padded.is_file():
            reason += f"; there is {padded.name}: an editor added .txt, rename it " \
                      f"{Path(path).name}"
    return reason


def read_text(path: str | os.PathLike[str]) -> str:
    """The text of the file at `path` (`decode_text`); OSError when it cannot be read, or
    when it is a device or a socket, which never end (`--world /dev/zero` filled 7 GB of
    memory in 20 s). A named pipe is read: the shell's `--world <(make-room)` is one."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        mode = stat.S_IFREG  # read_bytes says why, as for any file that cannot be read
    special = next((what for test, what in _SPECIAL_FILES if test(mode)), None)
    if special is not None:
        raise OSError(errno.EINVAL, f"it is {special}, not a file", os.fspath(path))
    return decode_text(Path(path).read_bytes())


_SPECIAL_FILES = ((stat.S_ISCHR, "a device"), (stat.S_ISBLK, "a device"),
                  (stat.S_ISSOCK, "a socket"))
