"""A port that plays a script: the client-side half of the transcript tests.

It checks every byte the driver writes against the script and answers with the scripted
lines, so the driver is tested against literal text rather than against our own twin.
Its clock stands still unless a test lets time pass (`port.clock.sleep`), as the `~ S`
lines of a transcript do: the driver judges position counters against elapsed time.
"""

from __future__ import annotations

import serial


class ScriptClock:
    """Time as a script tells it: it moves only when told to."""

    def __init__(self) -> None:
        self.t = 0.0

    def now(self) -> float:
        return self.t

    def sleep(self, seconds: float) -> None:
        self.t += seconds


class ScriptedPort:
    def __init__(self, script: list[tuple[bytes, list[bytes]]]) -> None:
        # each entry: the exact bytes expected from the host, then what the robot answers
        self.script = list(script)
        self.timeout: float | None = None
        self.clock = ScriptClock()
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

    def read(self, size: int = 1) -> bytes:
        out = bytes(self._rx[:size])
        del self._rx[:size]
        return out

    @property
    def in_waiting(self) -> int:
        return len(self._rx)

    def reset_input_buffer(self) -> None:
        self._rx.clear()
        self._rx += b"".join(self._late)  # a late reply lands after the drain
        self._late.clear()

    def close(self) -> None:
        self.closed = True
