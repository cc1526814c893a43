"""Opening the link: a device path for a real robot, a `ksim://` URL for the twin."""

from __future__ import annotations

import errno
import os
from dataclasses import dataclass
from typing import Any

import serial
import serial.tools.list_ports

from exmor.khepera.driver import Khepera
from exmor.khepera.errors import KheperaError
from exmor.khepera.profiles import KHEPERA_1, RobotProfile

HANDLER_PACKAGE = "exmor.khepera.urlhandler"
if HANDLER_PACKAGE not in serial.protocol_handler_packages:
    serial.protocol_handler_packages.append(HANDLER_PACKAGE)


class CannotOpen(KheperaError):
    """The port named by the user could not be opened."""


PORTS_HINT = "`exmor ports` lists this machine's serial ports"

_REASONS = {
    errno.ENOENT: "no such device (is the robot's cable or adapter plugged in?)",
    errno.ENODEV: "no such device (is the robot's cable or adapter plugged in?)",
    errno.ENXIO: "no such device (is the robot's cable or adapter plugged in?)",
    errno.EACCES: "permission denied (on Linux: join the dialout group, then log in again)",
    errno.EPERM: "permission denied (on Linux: join the dialout group, then log in again)",
    errno.EBUSY: "the device is busy: another program has it open",
    errno.ENOTTY: "not a serial port",
    errno.EISDIR: "a folder, not a serial device",
}


def _errno_of(exc: BaseException) -> int | None:
    """The operating system's error number behind pyserial's exception, if any: its own
    text repeats the number and the path ("[Errno 2] could not open port X: [Errno 2]
    No such file or directory: 'X'"), and a failed configuration hides it in a tuple."""
    seen: BaseException | None = exc
    while seen is not None:
        number = getattr(seen, "errno", None)
        if isinstance(number, int):
            return number
        if seen.args and isinstance(seen.args[0], int):
            return seen.args[0]  # termios.error(25, 'Inappropriate ioctl for device')
        seen = seen.__cause__ or seen.__context__
    return None


def device_problem(target: str, exc: BaseException) -> str:
    """Why the device `target` did not open, said once, with where to look next."""
    number = _errno_of(exc)
    if number is None:
        reason = str(exc)
    else:
        reason = _REASONS.get(number) or os.strerror(number).lower()
    return f"cannot open {target}: {reason}; {PORTS_HINT}"


def open_port(target: str, *, baud: int = 9600, timeout: float = 0.5, stop_bits: int = 2,
              **options: Any):
    """A pyserial port for `target`: a device (`/dev/ttyUSB0`, `COM3`) or a URL (`ksim://...`).

    Real ports are opened 8 data bits, no parity, `stop_bits` (2, as the Khepera's RS-232
    expects; an e-puck's Bluetooth or USB serial takes 1), without flow control. `options`
    reach the URL handler (for the twin: `clock=`, `world=`, ...).
    """
    try:
        if "://" in target:
            return serial.serial_for_url(target, baudrate=baud, timeout=timeout, **options)
        if options:
            raise TypeError(f"options {sorted(options)} only apply to URLs, not to {target}")
        return serial.Serial(
            target,
            baudrate=baud,
            bytesize=serial.EIGHTBITS,
            parity=serial.PARITY_NONE,
            stopbits=serial.STOPBITS_TWO if stop_bits == 2 else serial.STOPBITS_ONE,
            timeout=timeout,
            xonxoff=False,
            rtscts=False,
            dsrdtr=False,
        )
    except (serial.SerialException, OSError, ValueError) as exc:
        if "://" in target:  # the twin's URL: its handler's message names the option
            reason = str(exc).removeprefix(f"{target}: ")
            raise CannotOpen(f"cannot open {target}: {reason}") from exc
        raise CannotOpen(device_problem(target, exc)) from exc


def connect(
    target: str,
    *,
    baud: int = 9600,
    timeout: float = 0.5,
    retries: int = 2,
    terminator: bytes = b"\n",
    profile: RobotProfile | None = None,
    **options: Any,
) -> Khepera:
    """Open `target` and wrap it in a driver; use as `with connect(...) as robot:`.

    `profile` is the robot's (default: a twin's own model, else a Khepera I).
    """
    stop_bits = 2 if profile is None else profile.stop_bits
    port = open_port(target, baud=baud, timeout=timeout, stop_bits=stop_bits, **options)
    if profile is None:
        profile = getattr(getattr(port, "robot", None), "profile", KHEPERA_1)
    return Khepera(port, timeout=timeout, retries=retries, terminator=terminator,
                   profile=profile)


@dataclass(frozen=True)
class PortInfo:
    device: str
    description: str
    hardware_id: str


def list_ports() -> list[PortInfo]:
    """The serial ports this machine has, as pyserial finds them."""
    found = serial.tools.list_ports.comports()
    return [PortInfo(p.device, p.description or "", p.hwid or "") for p in sorted(found)]
