"""The `exmor` command line as a user types it."""

import subprocess
import sys

from tests.conftest import ROOT


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "exmor", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=60)


def test_ports_lists_the_twin_and_exits_zero():
    out = run("ports")
    assert out.returncode == 0
    assert "ksim://" in out.stdout


def test_version():
    out = run("--version")
    assert out.returncode == 0 and out.stdout.startswith("exmor ")


def test_twin_with_a_bad_world_says_why(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("width = 600\nheight = -1\n")
    out = run("twin", "--pty", "--world", str(bad))
    assert out.returncode == 2
    assert str(bad) in out.stderr and "height" in out.stderr
