"""A port that plays a script: the client-side half of the transcript tests.

It checks every byte the driver writes against the script and answers with the scripted
lines, so the driver is tested against literal text rather than against our own twin.
"""

from __future__ import annotations

import serial


class ScriptedPort:
    def __init__(self, script: list[tuple[bytes, list[bytes]]]) -> None:
        # each entry: the exact bytes expected from the host, then what the robot answers
        self.script = list(script)
        self.timeout: float | None = None
        self.written: list[bytes] = []
        self.closed = False
        self.fail_after: int | None = None  # writes before the "cable is pulled"
        self._rx = bytearray()
        self._late: list[bytes] = []  # arrives only after the next drain

    def write(self, data: bytes) -> int:
        if self.closed:
            raise serial.PortNotOpenError()
        if self.fail_after is not None and len(self.written) >= self.fail_after:
            raise serial.SerialException("device reports readiness to read but returned no data")
        self.written.append(bytes(data))
        if not self.script:
            raise AssertionError(f"unexpected write {data!r}: the script is finished")
        expected, replies = self.script.pop(0)
        if data != expected:
            raise AssertionError(f"driver wrote {data!r}, the script expected {expected!r}")
        for r in replies:
            if r.startswith(b"LATE:"):
                self._late.append(r[5:])
            else:
                self._rx += r
        return len(data)

    def read_until(self, expected: bytes = b"\n", size: int | None = None) -> bytes:
        end = self._rx.find(expected)
        if end < 0:
            out = bytes(self._rx)  # a timeout: whatever partial line there is
            self._rx.clear()
            return out
        out = bytes(self._rx[: end + len(expected)])
        del self._rx[: end + len(expected)]
        return out

    def reset_input_buffer(self) -> None:
        self._rx.clear()
        self._rx += b"".join(self._late)  # a late reply lands after the drain
        self._late.clear()

    def close(self) -> None:
        self.closed = True
