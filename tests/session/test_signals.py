"""Ctrl-C and SIGTERM at any moment of `exmor run` end it cleanly: no traceback, the
sidecar says `interrupted`, the robot's last command is D,0,0 wherever a link was open,
and the exit status is 130 (143 for SIGTERM).

Real processes, real signals, and a real serial line: the robot is the twin served on a
pseudo-terminal by this test, which sees every command the run sends and can hold back
a reply (the robot busy at start-up) or never give one (a robot gone silent).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
from collections.abc import Callable
from pathlib import Path

import pytest

from exmor.body import KHEPERA_I
from exmor.clock import WallClock
from exmor.khepera.twin.device import TwinDevice
from exmor.khepera.twin.factory import empty_box
from exmor.khepera.twin.pty_server import PtyTwinServer
from exmor.khepera.twin.robot import SimRobot

ROOT = Path(__file__).resolve().parents[2]
WAIT = 60  # s: only a hung run ever waits this long


class Responder:
    """The twin's device side, as the test wants it: every command is recorded; a command
    for which `silent` holds gets no reply, one for which `hold` holds gets its reply only
    at `release()`."""

    def __init__(self, silent: Callable[[bytes], bool] = lambda line: False,
                 hold: Callable[[bytes], bool] = lambda line: False) -> None:
        world = empty_box()
        self.device = TwinDevice(SimRobot(world, KHEPERA_I, seed=0), baud=9600, seed=0)
        self.robot = self.device.robot
        self.silent, self.hold = silent, hold
        self.held: list[bytes] = []
        self.commands: list[bytes] = []  # every command line received, in order
        self._partial = b""
        self.seen = threading.Condition()
        self.server = PtyTwinServer(self, WallClock())
        self._thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self._thread.start()

    def receive(self, data: bytes, t: float) -> list[tuple[float, bytes]]:
        outputs = self.device.receive(data, t)
        self._partial += data
        *complete, self._partial = self._partial.replace(b"\r", b"\n").split(b"\n")
        lines = [line for line in complete if line]
        with self.seen:
            self.commands += lines
            self.seen.notify_all()
        if any(self.silent(line) for line in lines):
            return []
        if any(self.hold(line) for line in lines):
            self.held += [chunk for _, chunk in outputs]
            return []
        return outputs

    def banner_output(self, t: float) -> list[tuple[float, bytes]]:
        return self.device.banner_output(t)

    def wait_for(self, test: Callable[[list[bytes]], bool]) -> None:
        with self.seen:
            assert self.seen.wait_for(lambda: test(self.commands), timeout=WAIT), \
                self.commands[-5:]

    def release(self) -> None:
        os.write(self.server._master, b"".join(self.held))
        self.held.clear()

    def close(self) -> None:
        self.server.stop()
        self._thread.join(timeout=5)
        self.server.close()


@pytest.fixture
def options(tmp_path):
    """A patient link (a reply may take 5 s, no retry), so that the moment the test
    signals is surely inside the wait it means."""
    path = tmp_path / "options.toml"
    path.write_text("[link]\ntimeout = 5.0\nretries = 0\n")
    return path


def start_run(port: str, log: Path, options: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "exmor", "run", "--port", port, "--options", str(options),
         "--level", "forward", "--max-time", "600", "--json", "--log", str(log), *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)


def finished(proc: subprocess.Popen) -> tuple[int, dict, str]:
    out, err = proc.communicate(timeout=WAIT)
    assert "Traceback" not in err, err
    return proc.returncode, json.loads(out), err


def test_a_ctrl_c_while_the_start_waits_on_the_robot_ends_the_run_before_it_moves(
        tmp_path, options):
    robot = Responder(hold=lambda line: line.startswith(b"G"))
    try:
        log = tmp_path / "run.csv"
        proc = start_run(robot.server.path, log, options)
        robot.wait_for(lambda commands: b"G,0,0" in commands)  # the start's reset: held
        proc.send_signal(signal.SIGINT)
        robot.release()
        status, result, err = finished(proc)
    finally:
        robot.close()
    assert status == 130, err
    assert result["outcome"] == "interrupted" and "Ctrl-C" in result["message"]
    assert result["ticks"] <= 1  # ended at the first tick boundary, at the latest
    assert robot.commands[-1] == b"D,0,0"
    assert json.loads(log.with_suffix(".json").read_text())["result"]["outcome"] == \
        "interrupted"


def test_a_second_ctrl_c_while_d00_waits_on_a_silent_robot_ends_the_run_cleanly(
        tmp_path, options):
    robot = Responder(silent=lambda line: line == b"D,0,0")
    try:
        log = tmp_path / "run.csv"
        proc = start_run(robot.server.path, log, options)
        robot.wait_for(lambda commands: len(commands) > 60)  # the run is under way
        proc.send_signal(signal.SIGINT)
        robot.wait_for(lambda commands: commands[-1] == b"D,0,0")  # no reply will come
        proc.send_signal(signal.SIGINT)
        status, result, err = finished(proc)
    finally:
        robot.close()
    assert status == 130, err
    assert result["outcome"] == "interrupted"
    assert "could not stop the motors: Ctrl-C while waiting for the robot to confirm " \
           "'D,0,0' (it was sent)" in err
    assert robot.commands[-1] == b"D,0,0"
    meta = json.loads(log.with_suffix(".json").read_text())
    assert meta["result"]["outcome"] == "interrupted"
    rows = log.read_text().splitlines()
    assert len(rows) - 1 == result["ticks"]  # every tick's row, the header above them


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_signal_while_the_files_are_read_ends_the_run_before_its_first_tick(
        sig, tmp_path):
    """The world is a pipe this test writes only after signalling: the run is surely
    still starting up (reading its files) when the signal comes."""
    world = tmp_path / "world.toml"
    os.mkfifo(world)
    log = tmp_path / "run.csv"
    proc = subprocess.Popen(
        [sys.executable, "-m", "exmor", "run", "--world", str(world), "--max-time", "600",
         "--json", "--log", str(log)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    with open(world, "w", encoding="utf-8") as pipe:  # returns once the run opened it
        proc.send_signal(getattr(signal, sig))
        pipe.write((ROOT / "examples" / "worlds" / "empty.toml").read_text())
    status, result, err = finished(proc)
    assert status == 128 + getattr(signal, sig), err
    assert result["outcome"] == "interrupted" and result["ticks"] == 0
    assert ("Ctrl-C" if sig == "SIGINT" else "SIGTERM") in result["message"]
    meta = json.loads(log.with_suffix(".json").read_text())
    assert meta["result"]["outcome"] == "interrupted"


def test_two_signals_while_the_files_are_read_give_up_without_a_traceback(tmp_path):
    world = tmp_path / "world.toml"
    os.mkfifo(world)
    proc = subprocess.Popen(
        [sys.executable, "-m", "exmor", "run", "--world", str(world), "--max-time", "600"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    with open(world, "w", encoding="utf-8"):  # the run waits for the world's text
        for _ in range(WAIT * 5):  # two signals sent at once may arrive as one: repeat
            proc.send_signal(signal.SIGINT)
            try:
                out, err = proc.communicate(timeout=0.2)
                break
            except subprocess.TimeoutExpired:
                continue
    assert proc.returncode == 130
    assert "Traceback" not in err
    assert "exmor run: Ctrl-C (SIGINT) stopped the run while starting; nothing ran" in err
