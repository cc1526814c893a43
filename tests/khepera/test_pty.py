"""`exmor twin --pty` driven by a client that is not ours: raw os.read/os.write on the device."""

from __future__ import annotations

import os
import select
import signal
import time

import pytest

from exmor.khepera.ports import connect
from tests.conftest import twin_on_pty


@pytest.fixture
def pty_twin():
    with twin_on_pty() as served:
        yield served


def exchange(fd: int, command: bytes, timeout: float = 5.0) -> bytes:
    """Write one command and read one reply line, the way a C client would."""
    os.write(fd, command)
    reply = b""
    deadline = time.monotonic() + timeout
    while not reply.endswith(b"\r\n"):
        left = deadline - time.monotonic()
        ready, _, _ = select.select([fd], [], [], max(0.0, left))
        if not ready:
            raise AssertionError(f"no reply to {command!r}; got {reply!r}")
        reply += os.read(fd, 256)
    return reply


@pytest.mark.parametrize("terminator", [b"\n", b"\r", b"\n\0"], ids=["LF", "CR", "LF+NUL"])
def test_a_third_party_client_drives_the_twin(pty_twin, terminator):
    proc, path = pty_twin
    assert path.startswith("/dev/")
    fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
    try:
        def ask(cmd: str) -> str:
            return exchange(fd, cmd.encode() + terminator).decode()

        assert ask("A,3800,800,100") == "a\r\n"
        assert ask("N") == "n,0,0,0,0,0,0,0,0\r\n"
        assert ask("O").startswith("o,") and len(ask("O").split(",")) == 9
        assert ask("G,0,0") == "g\r\n"
        assert ask("D,5,5") == "d\r\n"
        time.sleep(0.3)
        left, right = (int(v) for v in ask("H").strip().split(",")[1:])
        assert left == right and left >= 5 * 100 * 0.3 * 0.9
        assert ask("D,0,0") == "d\r\n"
        assert ask("D,999,0") == "z,Protocol error\r\n"
    finally:
        os.close(fd)


def test_the_client_may_close_and_reopen_the_device(pty_twin):
    _, path = pty_twin
    for _ in range(2):
        fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
        assert exchange(fd, b"B\n") == b"b,5.02,5.01\r\n"
        os.close(fd)


def test_our_driver_opens_the_pty_as_a_device_path(pty_twin):
    _, path = pty_twin
    with connect(path, baud=38400, timeout=2.0) as robot:
        assert robot.version() == ("5.02", "5.01")
        robot.set_position(0, 0)
        assert robot.position() == (0, 0)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_ends_the_server_cleanly(pty_twin, sig):
    proc, _ = pty_twin
    proc.send_signal(sig)
    assert proc.wait(timeout=10) == 0
