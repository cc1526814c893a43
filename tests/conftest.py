"""Shared fixtures: a seeded twin on simulated time, a driver on it, and `--robot=DEVICE`."""

from __future__ import annotations

import os
import select
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from hypothesis import settings

# The property tests draw the same examples on every run (derived from each test's code),
# so a run's verdict depends on the code alone: CI and a student's machine agree, and a
# failure can be reproduced. To hunt for new failing inputs, draw fresh ones:
# `pytest --hypothesis-profile=explore` (or `--hypothesis-seed=N` with it).
settings.register_profile("repeatable", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile("repeatable")

ROOT = Path(__file__).resolve().parents[1]
WORLDS = ROOT / "examples" / "worlds"
TEST_WORLDS = Path(__file__).parent / "khepera" / "worlds"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--robot", metavar="DEVICE", default=None,
                     help="also run the contract suite against a real Khepera on DEVICE")
    parser.addoption("--robot-baud", type=int, default=0,
                     help="baud rate of --robot (default: its model's usual rate)")
    parser.addoption("--robot-model", default="khepera1",
                     choices=("khepera1", "khepera2", "epuck"),
                     help="the model of the robot on --robot (a profile's name)")


def _cache_bytecode_for_children() -> None:
    """Let the hundreds of `exmor` processes the tests start share compiled bytecode.

    With PYTHONDONTWRITEBYTECODE set (as on our CI machines) every child compiled all of
    ExmoR's modules afresh, about 0.3 s each. The cache lives outside the tree
    (PYTHONPYCACHEPREFIX), so the checkout stays as clean as that setting keeps it."""
    if os.environ.pop("PYTHONDONTWRITEBYTECODE", None) is not None:
        os.environ.setdefault("PYTHONPYCACHEPREFIX",
                              os.path.join(tempfile.gettempdir(), "exmor-tests-pycache"))


def pytest_configure(config: pytest.Config) -> None:
    _cache_bytecode_for_children()
    # One robot, one serial cable: its tests cannot share it between xdist workers.
    if config.getoption("robot") and (getattr(config.option, "numprocesses", None) or 0):
        raise pytest.UsageError("--robot runs on one robot: leave out -n (or give -n 0)")


@pytest.fixture
def twin_url():
    """Build a `ksim://` URL for a world file, noise off unless asked."""

    def make(world: Path | str = TEST_WORLDS / "big_empty.toml", *, seed: int = 0,
             noise: bool = False, **extra: object) -> str:
        query = f"world={world}&seed={seed}&noise={int(noise)}"
        for key, value in extra.items():
            query += f"&{key}={value}"
        return f"ksim://?{query}"

    return make


@pytest.fixture
def twin(twin_url):
    """A driver on the twin (big empty world, noise off, simulated time, 9600 baud)."""
    from exmor.khepera.ports import connect

    robot = connect(twin_url(), baud=9600, timeout=0.2)
    yield robot
    robot.close()


@contextmanager
def twin_on_pty(*extra: str) -> Iterator[tuple[subprocess.Popen, str]]:
    """`exmor twin --pty` in another process (no noise, 38400 baud, the big empty world):
    the process and the device path it printed; killed at the end if still running."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "exmor", "twin", "--pty", "--no-noise", "--baud", "38400",
         "--world", str(TEST_WORLDS / "big_empty.toml"), *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        ready, _, _ = select.select([proc.stdout], [], [], 30)
        assert ready, "exmor twin --pty printed no device path"
        yield proc, proc.stdout.readline().strip()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
