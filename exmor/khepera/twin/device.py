"""The twin's device side: bytes in, bytes out, as the robot's serial interface behaves.

The device frames incoming bytes into command lines (CR, LF or CRLF; empty lines ignored;
NUL bytes skipped), has the robot's firmware (firmware.py: the profile's command set)
execute each on the `SimRobot`, and sends its reply. It also keeps the link's timing:
every exchange costs the time its bytes take on the wire at the robot's baud rate (a
start bit, 8 data bits and the profile's stop bits a character: 11 on a Khepera, 10 on an
e-puck) plus a processing delay, so a control cycle costs the same time on the twin as
on the cable. Replies carry the time at which their last byte has arrived; the port or
the pty server delivers them then.
"""

from __future__ import annotations

import functools
import re
from collections import deque
from typing import NamedTuple

import numpy as np

from exmor.khepera import protocol
from exmor.khepera.twin.faults import FaultKind, FaultPlan
from exmor.khepera.twin.firmware import firmware_for
from exmor.units import wire_seconds

MAX_LINE = 128  # a longer line without terminator is refused and dropped
_ONE_LINE = re.compile(rb"[^\r\n\0]+\n\Z").match
"""A write that is exactly one non-empty line ended by LF, nothing else."""


class Exchange(NamedTuple):
    """One command as the device saw it, for transcripts and tests (a named tuple: one is
    made per command)."""

    time: float  # when the command was executed
    command: bytes  # without its terminator
    reply: bytes | None  # the line sent (with CR LF), None when a fault swallowed it


class TwinDevice:
    """The robot's serial interface, in front of a `SimRobot`."""

    def __init__(
        self,
        robot,
        *,
        baud: int | None = None,
        processing_delay: float = 0.001,
        error_reply: bytes | None = None,
        banner: bytes | None = None,
        versions: tuple[str, str] | None = None,
        faults: FaultPlan | None = None,
        seed: int | None = 0,
        transcript_size: int = 1000,
    ) -> None:
        """`baud` None is the robot's default rate; `error_reply`, `banner` and (a
        Khepera's) `versions` None are its firmware's."""
        profile = robot.profile
        baud = profile.default_baud if baud is None else baud
        if baud < 0 or processing_delay < 0:
            raise ValueError("baud and processing delay must not be negative")
        firmware = firmware_for(robot, versions)
        self.robot = robot
        self.firmware = firmware
        self.baud = baud  # 0: no wire time at all (an instant link)
        self.bits_per_char = 1 + 8 + profile.stop_bits
        # Wire time of n characters, remembered per n: a command and its reply ask twice.
        self._wire = functools.lru_cache(maxsize=512)(functools.partial(
            wire_seconds, baud=baud, bits_per_char=self.bits_per_char))
        self.host_baud_matters = profile.host_baud_matters
        self.processing_delay = processing_delay
        error_reply = firmware.error_reply if error_reply is None else error_reply
        self.error_reply = error_reply.rstrip(b"\r\n") + protocol.REPLY_TERMINATOR
        self.banner = firmware.banner if banner is None else banner
        self._parse = firmware.parse
        self._handlers = firmware.handlers
        self.faults = faults if faults is not None else FaultPlan()
        self.transcript: deque[Exchange] = deque(maxlen=transcript_size)
        self.disconnected = False
        self._fault_rng = np.random.default_rng(seed)
        self._line = bytearray()
        self._line_too_long = False
        self._rx_free = 0.0  # when the host-to-robot wire is free again
        self._busy_until = 0.0  # when the robot has finished sending its last reply

    # -- bytes in, replies out -------------------------------------------------------

    def banner_output(self, t: float) -> list[tuple[float, bytes]]:
        """The reset banner as sent at time `t` (on power-up or reset)."""
        ready = max(t, self._busy_until) + self._wire(len(self.banner))
        self._busy_until = ready
        return [(ready, self.banner)]

    def receive(self, data: bytes, t: float, host_baud: int | None = None) -> list[tuple[float, bytes]]:
        """Feed bytes written by the host at time `t`; return (ready time, bytes) to send.

        `host_baud` is the rate the host's port is set to; when it is not the robot's, the
        robot understands nothing and what comes back is noise, as on a real cable (not
        over Bluetooth or USB, where the host's rate never reaches the robot).
        """
        if self.disconnected:
            return []
        start = max(t, self._rx_free)
        self._rx_free = start + self._wire(len(data))
        if (host_baud is not None and self.baud and host_baud != self.baud
                and self.host_baud_matters):
            noise = self._noise(max(1, len(data) * host_baud // self.baud))
            ready = max(self._rx_free, self._busy_until) + self._wire(len(noise))
            self._busy_until = ready
            return [(ready, noise)]
        if (not self._line and not self._line_too_long and data[-1:] == b"\n"
                and len(data) <= MAX_LINE + 1 and _ONE_LINE(data) is not None):
            # The usual write: one whole command and LF; its bytes need no framing one by one.
            return self._execute(data[:-1], False, self._rx_free)
        out: list[tuple[float, bytes]] = []
        for i, byte in enumerate(data):
            if byte in (0x0A, 0x0D):
                line, too_long = bytes(self._line), self._line_too_long
                self._line.clear()
                self._line_too_long = False
                if line or too_long:
                    out.extend(self._execute(line, too_long, start + self._wire(i + 1)))
                    if self.disconnected:
                        break
            elif byte == 0x00:
                continue
            elif len(self._line) < MAX_LINE:
                self._line.append(byte)
            else:
                self._line_too_long = True
        return out

    # -- one command ----------------------------------------------------------------

    def _execute(self, line: bytes, too_long: bool, arrived: float) -> list[tuple[float, bytes]]:
        faults = self.faults.take_line(line)
        t_exec = max(arrived, self._busy_until) + self.processing_delay
        self.robot.advance_to(t_exec)
        if not faults:  # the usual case
            reply = self.error_reply if too_long else self._answer(line)
            self.transcript.append(Exchange(t_exec, line, reply))
            return self._send(t_exec, reply)
        kinds = {f.kind for f in faults}
        if FaultKind.RESET in kinds:
            self.firmware.reset()
            self.transcript.append(Exchange(t_exec, line, None))
            return self._send(t_exec, self.banner)
        reply = self.error_reply if too_long else self._answer(line)
        self.transcript.append(Exchange(t_exec, line, reply))
        sent = reply
        extra = 0.0
        behind: list[bytes] = []  # stray lines sent once the reply is out
        for fault in faults:
            if fault.kind is FaultKind.DROP:
                sent = b""
            elif fault.kind is FaultKind.GARBLE and sent:
                sent = self._garble(sent)
            elif fault.kind is FaultKind.LATE:
                extra += fault.seconds
            elif fault.kind is FaultKind.NOISE:
                sent = self._noise(fault.size) + sent
            elif fault.kind is FaultKind.STRAY:
                stray = fault.line + protocol.REPLY_TERMINATOR
                if fault.where == "after":
                    behind.append(stray)
                else:
                    sent = stray + (sent if fault.where == "before" else b"")
        out = self._send(t_exec, sent, extra) if sent else []
        for stray in behind:
            out += self._send(max(t_exec, self._busy_until), stray)
        if FaultKind.DISCONNECT in kinds:
            self.disconnected = True
        return out

    def _send(self, t: float, data: bytes, extra: float = 0.0) -> list[tuple[float, bytes]]:
        ready = t + self._wire(len(data))
        self._busy_until = ready
        return [(ready + extra, data)]

    def _answer(self, line: bytes) -> bytes:
        try:
            letter, args = self._parse(line)
        except protocol.CommandError:
            return self.error_reply
        return self._handlers[letter](args)

    # -- helpers --------------------------------------------------------------------

    def _garble(self, reply: bytes) -> bytes:
        """Overwrite some bytes of the reply's first line with bytes the robot never sends
        in a reply (the firmware's `garble_bytes`).

        A garble that turns a digit into another digit cannot be detected without a
        checksum, which the protocol lacks; the twin injects only detectable ones. Only
        the first line is touched: it is the one a client checks (the line after an
        e-puck's `v,...` is text that any bytes could be).
        """
        end = reply.find(protocol.REPLY_TERMINATOR)
        if end < 1:  # no line to garble: the whole of it
            end = len(reply)
        body, rest = bytearray(reply[:end]), reply[end:]
        alphabet = self.firmware.garble_bytes
        for _ in range(max(1, len(body) // 8)):
            i = int(self._fault_rng.integers(len(body)))
            body[i] = alphabet[int(self._fault_rng.integers(len(alphabet)))]
        return bytes(body) + rest

    def _noise(self, size: int) -> bytes:
        return self._fault_rng.integers(0, 256, size=size, dtype=np.uint8).tobytes()
