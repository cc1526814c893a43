"""A crash while saving never leaves a half-written file: the old one stays whole."""

from __future__ import annotations

import os

import pytest

from exmor import atomic
from exmor.atomic import write_text_atomically
from exmor.language.names import DEFAULT_NAMES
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


def test_a_new_file_gets_the_umask_s_mode_and_a_replaced_one_keeps_its_own(tmp_path):
    """mkstemp's private 0600 must not reach the saved file (it did, whatever the umask)."""
    old = os.umask(0o027)
    try:
        write_text_atomically(tmp_path / "new.toml", "a = 1\n")
    finally:
        os.umask(old)
    assert oct((tmp_path / "new.toml").stat().st_mode & 0o777) == oct(0o640)
    shared = tmp_path / "shared.toml"
    shared.write_text("a = 1\n")
    shared.chmod(0o664)
    write_text_atomically(shared, "a = 2\n")
    assert oct(shared.stat().st_mode & 0o777) == oct(0o664) and shared.read_text() == "a = 2\n"


def test_missing_folders_are_created_as_for_every_output(tmp_path):
    write_text_atomically(tmp_path / "a" / "b" / "c.toml", "a = 1\n")
    assert (tmp_path / "a" / "b" / "c.toml").read_text() == "a = 1\n"
