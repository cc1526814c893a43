"""Opening the link: a device path for a real robot, a `ksim://` URL for the twin."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import serial
import serial.tools.list_ports

from exmor.khepera.driver import Khepera
from exmor.khepera.errors import KheperaError

HANDLER_PACKAGE = "exmor.khepera.urlhandler"
if HANDLER_PACKAGE not in serial.protocol_handler_packages:
    serial.protocol_handler_packages.append(HANDLER_PACKAGE)


class CannotOpen(KheperaError):
    """The port named by the user could not be opened."""


def open_port(target: str, *, baud: int = 9600, timeout: float = 0.5, **options: Any):
    """A pyserial port for `target`: a device (`/dev/ttyUSB0`, `COM3`) or a URL (`ksim://...`).

    Real ports are opened 8N2 without flow control, as the Khepera's RS-232 expects.
    `options` reach the URL handler (for the twin: `clock=`, `world=`, ...).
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
            stopbits=serial.STOPBITS_TWO,
            timeout=timeout,
            xonxoff=False,
            rtscts=False,
            dsrdtr=False,
        )
    except (serial.SerialException, OSError, ValueError) as exc:
        raise CannotOpen(f"cannot open {target}: {exc}") from exc


def connect(
    target: str,
    *,
    baud: int = 9600,
    timeout: float = 0.5,
    retries: int = 2,
    terminator: bytes = b"\n",
    **options: Any,
) -> Khepera:
    """Open `target` and wrap it in a driver; use as `with connect(...) as robot:`."""
    port = open_port(target, baud=baud, timeout=timeout, **options)
    return Khepera(port, timeout=timeout, retries=retries, terminator=terminator)


@dataclass(frozen=True)
class PortInfo:
    device: str
    description: str
    hardware_id: str


def list_ports() -> list[PortInfo]:
    """The serial ports this machine has, as pyserial finds them."""
    found = serial.tools.list_ports.comports()
    return [PortInfo(p.device, p.description or "", p.hwid or "") for p in sorted(found)]
