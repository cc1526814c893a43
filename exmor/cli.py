"""The `exmor` command line: one entry point, one subcommand per job."""

from __future__ import annotations

import argparse
import atexit
import importlib
import logging
import os
import signal
import sys
from collections.abc import Collection, Sequence
from typing import Any, TextIO

from exmor import __version__
from exmor.commands import SUMMARIES
from exmor.coordinate_options import ExmorArgumentParser

EXIT_INTERRUPTED = 128 + signal.SIGINT  # 130, as shells report Ctrl-C
EXIT_BROKEN_PIPE = 128 + 13  # 141, as for a process the SIGPIPE ended
EXIT_FAILED = 1


def build_parser(full: Collection[str] = SUMMARIES) -> argparse.ArgumentParser:
    """The command line with the commands in `full` defined in full (all by default) and
    the others by name and summary, what `--help` lists: a command run from the shell
    loads its own modules alone."""
    parser = ExmorArgumentParser(
        prog="exmor",
        description="ExmoR: test control algorithms on a Khepera I robot or on its twin. "
                    "Without a command it opens the window (`exmor gui`).",
    )
    parser.add_argument("--version", action="version", version=f"exmor {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log more detail to stderr")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, summary in SUMMARIES.items():
        if name in full:
            importlib.import_module(f"exmor.commands.{name}").add_parser(sub)
        else:
            sub.add_parser(name, help=summary)
    return parser


def command_named(argv: Sequence[str]) -> str | None:
    """The command `argv` runs: its first word that is not an option (`exmor`'s own options
    take no value), when that is a command; None for none or a misspelt one."""
    word = next((a for a in argv if not a.startswith("-")), None)
    return word if word in SUMMARIES else None


def entry() -> int:
    """The `exmor` process: `main()`, then an exit no further signal can cut short.

    A signal that comes after the command is done (the user pressing Ctrl-C again while
    the interpreter shuts down) would end the process with the signal's own status, or a
    traceback, instead of the command's. From here on it ends the process at once, with
    the command's status and what was printed flushed; and once the interpreter's own
    teardown begins (after `atexit`), which puts Python's handlers back to the system's
    defaults, signals are ignored."""
    sys.stdout = _Stdout(sys.stdout)
    try:
        status = main()
        sys.stdout.flush()  # here, not in the interpreter's teardown: ours to tell
    except KeyboardInterrupt:  # between the command's own handlers and here
        status = EXIT_INTERRUPTED
    except OutputLost as lost:
        status = _output_lost(lost.failure)

    def exit_now(_signum: int, _frame: object) -> None:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, RuntimeError, ValueError):  # closed, or flushing already
                pass
        os._exit(status)

    def ignore_signals() -> None:
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, signal.SIG_IGN)

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, exit_now)
    atexit.register(ignore_signals)
    return status


class OutputLost(Exception):
    """What was printed could not reach stdout (`failure`, the OSError): no command's
    own file handling may take it for its files' error."""

    def __init__(self, failure: OSError) -> None:
        super().__init__(str(failure))
        self.failure = failure


class _Stdout:
    """stdout, whose write failures are `OutputLost`: told from any other OSError."""

    def __init__(self, stream: TextIO) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        try:
            return self._stream.write(text)
        except OSError as exc:
            raise OutputLost(exc) from exc

    def flush(self) -> None:
        try:
            self._stream.flush()
        except OSError as exc:
            raise OutputLost(exc) from exc

    def __getattr__(self, name: str) -> Any:  # isatty, fileno, encoding, …
        return getattr(self._stream, name)


def _output_lost(exc: OSError) -> int:
    """The status when stdout failed: a reader gone (`| head`) quietly, as with SIGPIPE;
    a full disk (`> /dev/full`) said on stderr."""
    _quiet_stdout()
    if isinstance(exc, BrokenPipeError):
        return EXIT_BROKEN_PIPE
    print(f"exmor: the output could not be written: {exc.strerror or exc}", file=sys.stderr)
    return EXIT_FAILED


def _quiet_stdout() -> None:
    """Point stdout at the null device, so that the interpreter's last flush of what is
    still buffered neither fails nor prints a traceback."""
    if isinstance(sys.stdout, _Stdout):
        sys.stdout = sys.stdout._stream
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, sys.stdout.fileno())
        finally:
            os.close(devnull)
    except (OSError, ValueError):
        pass  # no stdout to quiet: nothing is left to flush into it either


def main(argv: Sequence[str] | None = None) -> int:
    try:  # Ctrl-C while the commands' modules load: no traceback either
        words = sys.argv[1:] if argv is None else list(argv)
        named = command_named(words)
        parser = build_parser([named] if named else [])
        args = parser.parse_args(words)
    except KeyboardInterrupt:
        print("exmor: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO,
                        format="exmor: %(message)s", stream=sys.stderr)
    try:
        if args.command is None:  # `exmor` alone opens the window
            from exmor.commands.gui import gui_command

            return gui_command(argparse.Namespace())
        return args.func(args)
    except KeyboardInterrupt:  # Ctrl-C where a command has no handler of its own
        print(f"exmor {args.command or 'gui'}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
