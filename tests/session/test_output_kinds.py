"""An output replaces only a file of its own kind (exmor.file_kinds): what ExmoR wrote
before is replaced run after run, anything else with the same name (another program's
map, a photo, a zip, the student's own JSON) is refused before the run and kept as it was.
Real processes on real files."""

from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from exmor.file_kinds import (BUNDLE, NPZ_MAP, PGM_MAP, PNG_PICTURE, ROS_MAP_DESCRIPTION,
                              RUN_LOG, RUN_LOG_SIDECAR, SECTOR_LOG, describe_content)
from exmor.session.runlog import COLUMNS
from tests.conftest import WORLDS
from tests.session.test_outputs import exmor

EXPLORE = ("--level", "explore", "--world", str(WORLDS / "one_obstacle.toml"), "--ideal",
           "--max-time", "3")


def kind_of(path: Path, kind) -> bool:
    data = path.read_bytes()
    return kind.recognises(data[:65536], data[-65536:])


def other_npz() -> bytes:
    buffer = io.BytesIO()
    np.savez(buffer, x=np.arange(3))
    return buffer.getvalue()


def other_zip() -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        archive.writestr("homework.txt", "my homework\n")
    return buffer.getvalue()


def test_the_run_log_kind_begins_with_the_log_s_own_header():
    assert RUN_LOG.begins == ",".join(COLUMNS[:2]).encode() + b","


def test_every_output_of_a_run_is_recognised_and_replaced_by_the_next_run(tmp_path):
    log, bundle = tmp_path / "run.csv", tmp_path / "run.zip"
    for out in ("map.png", "map.pgm", "map.npz"):
        for _ in range(2):
            result = exmor("run", *EXPLORE, "--log", str(log), "--map-out",
                           str(tmp_path / out), "--bundle", str(bundle))
            assert result.returncode in (0, 1), result.stderr  # 1: not explored in 3 s
            assert "is not" not in result.stderr
    for path, kind in ((log, RUN_LOG), (log.with_suffix(".json"), RUN_LOG_SIDECAR),
                       (tmp_path / "run.sectors.jsonl", SECTOR_LOG), (bundle, BUNDLE),
                       (tmp_path / "map.png", PNG_PICTURE), (tmp_path / "map.pgm", PGM_MAP),
                       (tmp_path / "map.yaml", ROS_MAP_DESCRIPTION),
                       (tmp_path / "map.npz", NPZ_MAP)):
        assert kind_of(path, kind), path


# (the option and its file, the file that is there, what the message says it is)
FOREIGN = [
    (["--map-out", "room.png"], "room.png", b"\x89PNG\r\n\x1a\n" + bytes(40),
     "--map-out {d}/room.png: is not a PNG picture ExmoR wrote (it is a PNG picture "
     "without ExmoR's mark"),
    (["--map-out", "map.pgm"], "map.pgm", b"P5\n4 4\n255\n" + bytes(16),
     "--map-out {d}/map.pgm: is not a map ExmoR wrote (PGM) (it is a PGM picture)"),
    (["--map-out", "map.pgm"], "map.yaml", b"robot: khepera\n",
     "--map-out {d}/map.pgm (its ROS map description {d}/map.yaml): is not a ROS map "
     "description (it begins 'robot: khepera')"),
    (["--map-out", "map.npz"], "map.npz", other_npz(),
     "--map-out {d}/map.npz: is not a map ExmoR wrote (NPZ) (it is a zip archive)"),
    (["--bundle", "class.zip"], "class.zip", other_zip(),
     "--bundle {d}/class.zip: is not an ExmoR bundle (it is a zip archive)"),
    (["--log", "goal.csv"], "goal.json", json.dumps({"goal": [300, -200]}).encode(),
     "--log {d}/goal.csv (its JSON sidecar {d}/goal.json): is not a run log's JSON sidecar "
     "(it begins '{{\"goal\": [300, -200]}}')"),
    (["--log", "run.csv"], "run.sectors.jsonl", b"my notes\n",
     "--log {d}/run.csv (its sector log {d}/run.sectors.jsonl): is not a sector log"),
]


@pytest.mark.parametrize("args, name, content, message", FOREIGN,
                         ids=[case[1] for case in FOREIGN])
def test_a_file_of_another_kind_is_refused_before_the_run_and_kept(args, name, content,
                                                                   message, tmp_path):
    there = tmp_path / name
    there.write_bytes(content)
    option, given = args
    result = exmor("run", *EXPLORE, option, str(tmp_path / given))
    assert result.returncode == 2
    assert message.format(d=tmp_path) in result.stderr, result.stderr
    assert "and would be replaced: give another name, or delete the file first" in result.stderr
    assert there.read_bytes() == content
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]  # nothing else was written


def test_an_empty_file_is_replaced_whatever_the_option(tmp_path):
    for name in ("room.png", "room.pgm", "room.yaml", "class.zip"):
        (tmp_path / name).write_bytes(b"")
    result = exmor("run", *EXPLORE, "--map-out", str(tmp_path / "room.png"),
                   "--bundle", str(tmp_path / "class.zip"))
    assert result.returncode in (0, 1), result.stderr
    result = exmor("run", *EXPLORE, "--map-out", str(tmp_path / "room.pgm"))
    assert result.returncode in (0, 1), result.stderr
    assert kind_of(tmp_path / "room.png", PNG_PICTURE) and kind_of(tmp_path / "class.zip", BUNDLE)
    assert kind_of(tmp_path / "room.yaml", ROS_MAP_DESCRIPTION)


@pytest.mark.parametrize("head, words", [
    (b"\x89PNG\r\n\x1a\n\x00\x00", "a PNG picture without ExmoR's mark"),
    (b"\xff\xd8\xff\xe0\x00\x10JFIF", "a JPEG picture without ExmoR's mark"),
    (b"%PDF-1.7\n", "a PDF document"),
    (b"\x00\x01\x02", "binary data"),
    (b"\n\n  \nfirst words here\nsecond", "it begins 'first words here'"),
    ("caf\u00e9 au lait".encode()[:4], "it begins 'caf'"),  # a character cut at the end
])
def test_a_refusal_says_what_the_file_seems_to_be(head, words):
    assert words in describe_content(head)
