"""The twin behind pyserial's port API, so the real driver runs on it unchanged.

`serial_for_url("ksim://?world=examples/worlds/empty.toml&seed=1")` returns one of these.
Time comes from an injected clock: with a `SimClock` (the default) a read that waits for
a reply advances simulated time to the moment the reply's last byte arrives, so runs are
deterministic and as fast as the CPU allows; with a `WallClock` it really waits.

What it does not model: modem lines (DTR/RTS are accepted and ignored), parity and
framing errors other than a baud-rate mismatch (which returns noise), and output
buffering (a write never blocks).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING
from urllib.parse import parse_qs, urlsplit

from serial.serialutil import PortNotOpenError, SerialBase, SerialException

from exmor.clock import Clock, SimClock, WallClock
from exmor.khepera.twin.device import TwinDevice
from exmor.khepera.twin.faults import FaultPlan
from exmor.khepera.twin.outbox import Outbox

if TYPE_CHECKING:
    from exmor.khepera.twin.robot import SimRobot

URL_OPTIONS = {
    "world": "path of a world TOML file (default: the empty box)",
    "robot": "the robot profile: khepera1 (default), khepera2 or epuck",
    "seed": "integer seed of all randomness (default 0)",
    "noise": "0 turns wheel, IR and ambient noise off (default 1)",
    "wheel_noise": "wheel slip, standard deviation as a fraction (default 0.05)",
    "robot_baud": "the rate the robot is jumpered to (default: the port's rate; an "
                  "e-puck's is 115200 whatever the port's)",
    "delay": "processing delay per command, ms (default 1)",
    "error": "the error reply line (default: the robot's, 'z,Protocol error' on a "
             "Khepera)",
    "banner": "1 sends the reset banner on open (default 0)",
    "clock": "'sim' (default) or 'wall' time",
    "rate": "wall clock speed-up, e.g. 2 (default 1)",
    "disconnect": "cut the link after N commands (fault injection)",
}


def _parse_url(url: str) -> dict[str, str]:
    parts = urlsplit(url)
    if parts.scheme != "ksim":
        raise SerialException(f"expected a ksim:// URL, got {url!r}")
    options: dict[str, str] = {}
    for key, values in parse_qs(parts.query, keep_blank_values=True).items():
        if key not in URL_OPTIONS:
            known = ", ".join(URL_OPTIONS)
            raise SerialException(f"{url}: unknown option {key!r}; known options: {known}")
        options[key] = values[-1]
    return options


def _url_number(opts: dict[str, str], key: str, default: str, *, whole: bool = False,
                low: float = 0.0, above: bool = False) -> float:
    """The URL option `key` as a number at least `low` (or `above` it), whole if asked;
    ValueError naming the option and what it takes (`delay=nan` gave three chained
    tracebacks, `seed=abc` "invalid literal for int() with base 10")."""
    text = opts.get(key, default)
    try:
        value = int(text) if whole else float(text)
    except ValueError:
        value = math.nan
    if not (value > low if above else value >= low) or not math.isfinite(value):
        kind = "a whole number" if whole else "a number"
        bound = f"above {low:g}" if above else f"at least {low:g}"
        what = URL_OPTIONS[key].split(" (default")[0]
        raise ValueError(f"{key}={text!r}: expected {kind} {bound} ({what})")
    return value


class TwinPort(SerialBase):
    """A pyserial port whose far end is the kinematic twin."""

    def __init__(self, *args, clock: Clock | None = None, robot=None,
                 faults: FaultPlan | None = None, **kwargs) -> None:
        self.clock: Clock | None = clock
        self.robot = robot
        self.faults = faults if faults is not None else FaultPlan()
        self.device: TwinDevice | None = None
        self._rx = bytearray()
        self._pending = Outbox()
        super().__init__(*args, **kwargs)

    # -- opening --------------------------------------------------------------------

    def open(self) -> None:
        if self.is_open:
            raise SerialException("port is already open")
        if self._port is None:
            raise SerialException("port must be configured before it can be used")
        opts = _parse_url(self._port)
        try:
            self._build(opts)
            if "disconnect" in opts:
                self.faults.disconnect_after(int(_url_number(opts, "disconnect", "0",
                                                             whole=True)))
        except (OSError, ValueError) as exc:
            raise SerialException(str(exc)) from exc
        self.is_open = True
        if opts.get("banner", "0") == "1":
            self._pending.put(self.device.banner_output(self.clock.now()))

    def _build(self, opts: dict[str, str]) -> None:
        from exmor.khepera.profiles import DEFAULT_ROBOT, robot_profile
        from exmor.khepera.twin.factory import empty_box, make_twin
        from exmor.khepera.twin.world_file import load_world

        seed = int(_url_number(opts, "seed", "0", whole=True))
        if opts.get("world") == "":
            raise ValueError("world=: expected the path of a world TOML file")
        if self.clock is None:
            kind = opts.get("clock", "sim")
            if kind == "sim":
                self.clock = SimClock()
            elif kind == "wall":
                self.clock = WallClock(_url_number(opts, "rate", "1", above=True))
            else:
                raise ValueError(f"clock must be 'sim' or 'wall', got {kind!r}")
        if self.robot is None:
            noise = opts.get("noise", "1") != "0"
            wheel_noise = (_url_number(opts, "wheel_noise", "0") if noise and "wheel_noise" in opts
                           else None)
            world = load_world(Path(opts["world"])) if "world" in opts else empty_box()
            profile = robot_profile(opts.get("robot", DEFAULT_ROBOT))
            self.robot = make_twin(world, seed=seed, noise=noise, wheel_noise=wheel_noise,
                                   profile=profile)
        self.robot.advance_to(max(self.robot.time, self.clock.now()))
        profile = self.robot.profile
        # Over Bluetooth or USB (an e-puck) the robot's rate is its own, not the port's.
        own_rate = self._baudrate if profile.host_baud_matters else profile.default_baud
        robot_baud = int(_url_number(opts, "robot_baud", str(own_rate), whole=True, above=True))
        error = opts["error"].encode("ascii") if "error" in opts else None
        self.device = TwinDevice(
            self.robot,
            baud=robot_baud,
            processing_delay=_url_number(opts, "delay", "1") / 1000.0,
            error_reply=error,
            faults=self.faults,
            seed=seed,
        )

    def close(self) -> None:
        self.is_open = False
        self._rx.clear()
        self._pending.clear()

    def _reconfigure_port(self) -> None:
        """Settings are accepted; the baud rate matters (a mismatch gives noise)."""

    # -- bytes ------------------------------------------------------------------------

    def _check(self) -> None:
        if not self.is_open:
            raise PortNotOpenError()
        if self.device.disconnected:
            raise SerialException("device disconnected (the twin's link was cut)")

    def write(self, data) -> int:
        if not self.is_open or self.device.disconnected:
            self._check()
        data = bytes(data)
        self._pending.put(self.device.receive(data, self.clock.now(), host_baud=self._baudrate))
        return len(data)

    def _deliver(self) -> None:
        pending = self._pending
        now = self.clock.now()
        if pending.first <= now:  # else nothing is due: no heap work
            self._rx += pending.take_ready(now)

    def _wait(self, expected: bytes | None, size: int | None) -> None:
        """Let time pass until `expected` has arrived (or `size` bytes have) or the timeout
        runs out."""
        clock, pending, rx = self.clock, self._pending, self._rx
        now = clock.now()
        deadline = None if self._timeout is None else now + self._timeout
        while True:
            if pending.first <= now:  # _deliver, in line: this loop runs for every reply
                rx += pending.take_ready(now)
            if (expected is not None and expected in rx) or (size is not None
                                                              and len(rx) >= size):
                return
            next_ready = pending.first
            if next_ready == math.inf:
                # Nothing more is on its way: with no timeout a real port would hang.
                if deadline is not None:
                    clock.sleep_until(deadline)
                return
            if deadline is not None and next_ready > deadline:
                clock.sleep_until(deadline)
                self._deliver()
                return
            clock.sleep_until(next_ready)
            now = clock.now()

    def read(self, size: int = 1) -> bytes:
        self._check()
        if size <= 0:
            return b""
        self._wait(None, size)
        out = bytes(self._rx[:size])
        del self._rx[:size]
        return out

    def read_until(self, expected: bytes = b"\n", size: int | None = None) -> bytes:
        if not self.is_open or self.device.disconnected:
            self._check()
        self._wait(expected, size)
        end = self._rx.find(expected)
        end = len(self._rx) if end < 0 else end + len(expected)
        if size is not None:
            end = min(end, size)
        out = bytes(self._rx[:end])
        del self._rx[:end]
        return out

    @property
    def in_waiting(self) -> int:
        if not self.is_open or self.device.disconnected:
            self._check()
        self._deliver()
        return len(self._rx)

    def reset_input_buffer(self) -> None:
        """Drop what has arrived; bytes still on the wire arrive later, as on a cable."""
        if not self.is_open or self.device.disconnected:
            self._check()
        self._deliver()
        self._rx.clear()

    def reset_output_buffer(self) -> None:
        self._check()

    @property
    def out_waiting(self) -> int:
        return 0

    def _update_dtr_state(self) -> None:
        """The twin has no modem lines: DTR is accepted and ignored."""

    def _update_rts_state(self) -> None:
        """RTS is accepted and ignored."""

    def _update_break_state(self) -> None:
        """A break condition is accepted and ignored."""


def open_twin_port(robot: SimRobot, *, baudrate: int, timeout: float | None,
                   clock: Clock | None = None) -> TwinPort:
    """An open port on `robot`, in simulated time unless a clock is given."""
    port = TwinPort(None, clock=clock, robot=robot, baudrate=baudrate, timeout=timeout)
    port.port = "ksim://"
    port.open()
    return port
