"""What each kind of file ExmoR writes looks like, so that an output replaces only its own.

An output option names a file. When that file exists and is not empty, ExmoR replaces it
only if it is of the kind the option writes: a run log where a run log goes, a picture
ExmoR made where a map picture goes. A name whose suffix says nothing (`--log
goal.rules`) and a file another program made (a ROS map saved as map.pgm, a photo called
room.png) are refused before the run starts, and the file stays as it was.

A kind is recognised by how it begins and by words it holds in its first or last 64 KB (a
zip lists its members at its end). Pictures carry a mark for this: a PNG a `Software`
text chunk, a JPEG a comment, both reading ExmoR.
"""

from __future__ import annotations

from dataclasses import dataclass

MARK = "ExmoR"
"""What a picture's `Software` text says (`QImage.setText(PICTURE_TEXT_KEY, MARK)`)."""

PICTURE_TEXT_KEY = "Software"

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PNG_MARK = b"tEXt" + PICTURE_TEXT_KEY.encode() + b"\x00" + MARK.encode()
"""A PNG's tEXt chunk as ExmoR's own encoder (maps.export) and Qt both write it."""

JPEG_MARK = f"{PICTURE_TEXT_KEY}: {MARK}".encode()
"""The comment (COM segment) Qt writes for a JPEG's text."""

_ZIP = b"PK\x03\x04"


@dataclass(frozen=True)
class FileKind:
    """One kind of file ExmoR writes, and how to tell it from every other file."""

    name: str
    """How messages call it: `--log a.rules: is not a run log …`."""
    begins: bytes = b""
    holds: tuple[bytes, ...] = ()

    def recognises(self, head: bytes, tail: bytes = b"") -> bool:
        """True for a file whose first bytes are `head` and last ones `tail` (they may
        overlap, or be the same for a short file)."""
        return head.startswith(self.begins) and all(
            word in head or word in tail for word in self.holds)


RUN_LOG = FileKind("run log", begins=b"tick,time,")
RUN_LOG_SIDECAR = FileKind("run log's JSON sidecar", begins=b"{", holds=(b'"log"', b'"columns"'))
SECTOR_LOG = FileKind("sector log", begins=b'{"t":', holds=(b'"picture"',))
TRIALS_TABLE = FileKind("table of trials", begins=b"file,goal,seed,")
FILES_SUMMARY = FileKind("summary of files", begins=b"rank,name,")
COMPARE_REPORT = FileKind("exmor compare report", begins=b"<!DOCTYPE html>",
                          holds=(b"<title>exmor compare:",))
CALIBRATION_PROFILE = FileKind("calibration profile", holds=(b"distances", b"[sensor."))
BUNDLE = FileKind("ExmoR bundle", begins=_ZIP, holds=(b"experiment.json", b"summary.txt"))
PNG_PICTURE = FileKind("PNG picture ExmoR wrote", begins=PNG_SIGNATURE, holds=(PNG_MARK,))
JPEG_PICTURE = FileKind("JPEG picture ExmoR wrote", begins=b"\xff\xd8", holds=(JPEG_MARK,))
PGM_MAP = FileKind("map ExmoR wrote (PGM)", begins=b"P5\n# ExmoR map")
ROS_MAP_DESCRIPTION = FileKind("ROS map description", begins=b"image: ",
                               holds=(b"occupied_thresh:",))
NPZ_MAP = FileKind("map ExmoR wrote (NPZ)", begins=_ZIP,
                   holds=(b"metadata.npy", b"prob.npy", b"known.npy"))

PICTURES = {".png": PNG_PICTURE, ".jpg": JPEG_PICTURE, ".jpeg": JPEG_PICTURE}
"""Screenshot formats: those a mark fits in (BMP and PPM have no place for one)."""

MAPS = {".png": PNG_PICTURE, ".pgm": PGM_MAP, ".npz": NPZ_MAP}
"""`--map-out`'s formats, by suffix (a .pgm has its ROS_MAP_DESCRIPTION beside it)."""


def describe_content(head: bytes) -> str:
    """What a file that begins with `head` seems to be, for a refusal's message."""
    for signature, mark, what in ((PNG_SIGNATURE, PNG_MARK, "a PNG picture"),
                                  (b"\xff\xd8", JPEG_MARK, "a JPEG picture")):
        if head.startswith(signature):
            if mark in head:
                return f"it is {what} ExmoR wrote"
            return f"it is {what} without ExmoR's mark: another program's, or an earlier ExmoR's"
    if head[:2] in (b"P5", b"P6") and head[2:3].isspace():
        return f"it is a {'PGM' if head[1:2] == b'5' else 'PPM'} picture"
    for signature, what in ((_ZIP, "a zip archive"), (b"%PDF", "a PDF document"),
                            (b"GIF8", "a GIF picture")):
        if head.startswith(signature):
            return f"it is {what}"
    if b"\x00" in head:
        return "it holds binary data"
    try:
        text = head.decode("utf-8")
    except UnicodeDecodeError as exc:
        if exc.start < len(head) - 3:  # not only a character cut at the 64 KB boundary
            return "it holds binary data"
        text = head[:exc.start].decode("utf-8")
    first = next((line for line in text.splitlines() if line.strip()), "")
    return f"it begins {first[:40]!r}"
