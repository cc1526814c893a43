"""`exmor` (or `exmor gui`): the desktop window, on the twin unless a port is given."""

from __future__ import annotations

import argparse
import signal
import sys

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

from exmor.session.options import default_options_path
from exmor.gui.arguments import add_arguments
from exmor.gui.host import SessionHost
from exmor.gui.main_window import MainWindow


def make_window(args: argparse.Namespace) -> MainWindow:
    """The window with its host, connected as the arguments say."""
    host = SessionHost(args.options or default_options_path())
    window = MainWindow(host)
    if args.port:
        host.connect_port(args.port, args.baud or host.options.link.baud)
    else:
        host.connect_twin(args.world)
    return window


def main(argv: list[str] | None = None) -> int:
    """Create the application and the window, run the event loop; the exit status."""
    parser = argparse.ArgumentParser(prog="exmor gui", description="The ExmoR window.")
    add_arguments(parser)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setApplicationName("ExmoR")
    window = make_window(args)
    window.show()
    # Ctrl-C in the terminal closes the window (and so stops the robot) like Quit does.
    previous = signal.signal(signal.SIGINT, lambda *_: window.close())
    ticker = QTimer()
    ticker.start(200)  # lets Python run its signal handlers while Qt waits
    ticker.timeout.connect(lambda: None)
    try:
        return app.exec()
    finally:
        ticker.stop()
        signal.signal(signal.SIGINT, previous)
