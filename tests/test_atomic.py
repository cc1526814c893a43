"""A crash while saving never leaves a half-written file: the old one stays whole."""

from __future__ import annotations

import os

import pytest

from exmor import atomic
from exmor.atomic import write_text_atomically
from exmor.rules.names import DEFAULT_NAMES
from exmor.session.options import Options, load_options, save_options


def test_a_failure_before_the_rename_keeps_the_old_file_and_leaves_no_temporary(
        tmp_path, monkeypatch):
    target = tmp_path / "mine.rules"
    target.write_text("0: ir0<near; v=0, phi=r_fast\n")
    monkeypatch.setattr(atomic.os, "replace", lambda *a: (_ for _ in ()).throw(OSError("disk full")))
    with pytest.raises(OSError, match="disk full"):
        write_text_atomically(target, "0: half a rule")
    assert target.read_text() == "0: ir0<near; v=0, phi=r_fast\n"
    assert os.listdir(tmp_path) == ["mine.rules"]


def test_a_crash_in_the_middle_of_writing_options_keeps_the_saved_options(tmp_path,
                                                                         monkeypatch):
    path = tmp_path / "options.toml"
    save_options(path, Options(names=DEFAULT_NAMES))
    before = path.read_bytes()

    real_fdopen = os.fdopen

    class Crashing:
        def __init__(self, handle):
            self.handle = handle

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.handle.close()

        def write(self, data):
            self.handle.write(data[: len(data) // 2])
            raise KeyboardInterrupt  # the user pulled the plug half way through

    monkeypatch.setattr(atomic.os, "fdopen", lambda fd, mode: Crashing(real_fdopen(fd, mode)))
    with pytest.raises(KeyboardInterrupt):
        save_options(path, Options().replace(motor=Options().motor.replace(speed_limit=50)))
    assert path.read_bytes() == before
    assert load_options(path).motor.speed_limit == 20
    assert sorted(os.listdir(tmp_path)) == ["options.toml"]
