"""`exmor ports`: the serial ports a robot may be on, and the twin's `ksim://`."""

from __future__ import annotations

import argparse

from exmor.commands import SUMMARIES
from exmor.khepera.ports import list_ports


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("ports", help=SUMMARIES["ports"])
    p.set_defaults(func=ports_command)


def ports_command(args: argparse.Namespace) -> int:
    ports = list_ports()
    if not ports:
        print("no serial ports found on this machine")
    for p in ports:
        print(f"{p.device}\t{p.description}\t{p.hardware_id}")
    print("ksim://\tthe built-in Khepera twin (always available)")
    return 0
