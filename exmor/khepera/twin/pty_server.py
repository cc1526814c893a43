"""Serve the twin on a pseudo-terminal, so programs that are not ours can drive it.

Any Khepera client, in C, Python or Java, opens the printed device path (`/dev/pts/N`) as
it would open the robot's serial cable. The slave side is put in raw mode (no echo, no
line editing, no CR/LF translation), and the server keeps its own handle on the slave so
that a client closing and reopening the device does not end the session. Replies are
delivered when the wire time at the configured baud rate has passed, in wall time.
"""

from __future__ import annotations

import os
import select
import threading
import tty

from exmor.clock import Clock
from exmor.khepera.twin.device import TwinDevice
from exmor.khepera.twin.outbox import Outbox


class PtyTwinServer:
    """The twin's device side on the master end of a pty."""

    def __init__(self, device: TwinDevice, clock: Clock) -> None:
        self.device = device
        self.clock = clock
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)
        self.path = os.ttyname(self._slave)
        self._pending = Outbox()
        self._stop = threading.Event()
        self._wake_r, self._wake_w = os.pipe()

    def send_banner(self) -> None:
        self._pending.put(self.device.banner_output(self.clock.now()))

    def serve_forever(self) -> None:
        """Answer commands until `stop()` is called (from a signal handler or a thread)."""
        try:
            while not self._stop.is_set():
                next_ready = self._pending.next_ready()
                timeout = None if next_ready is None else max(0.0, next_ready - self.clock.now())
                readable, _, _ = select.select([self._master, self._wake_r], [], [], timeout)
                if self._wake_r in readable:
                    break
                if self._master in readable:
                    try:
                        data = os.read(self._master, 4096)
                    except OSError:
                        data = b""  # no client has the slave open right now
                    if data:
                        self._pending.put(self.device.receive(data, self.clock.now()))
                ready = self._pending.take_ready(self.clock.now())
                if ready:
                    os.write(self._master, ready)
        finally:
            self.robot_stop()

    def robot_stop(self) -> None:
        """A twin that loses its server stops its motors, like a robot losing power."""
        self.device.robot.set_speed(0, 0)

    def stop(self) -> None:
        """Ask `serve_forever` to return; safe from a signal handler or another thread."""
        self._stop.set()
        try:
            os.write(self._wake_w, b"x")
        except OSError:
            pass

    def close(self) -> None:
        for fd in (self._master, self._slave, self._wake_r, self._wake_w):
            try:
                os.close(fd)
            except OSError:
                pass
