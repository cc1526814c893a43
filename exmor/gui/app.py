"""`exmor` (or `exmor gui`): the desktop window, on the twin unless a port is given."""

from __future__ import annotations

import argparse
import signal
import sys
import time
from pathlib import Path
from typing import NoReturn

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

from exmor.behaviours.percept import Goal
from exmor.coordinate_options import ExmorArgumentParser
from exmor.session.options import default_options_path
from exmor.session.run_folder import default_runs_dir
from exmor.gui.arguments import add_arguments, save_picture, screenshot_problem
from exmor.gui.headless import display_problem, headless_if_no_display
from exmor.gui.host import SessionHost
from exmor.gui.main_window import MainWindow


EXIT_FAILED, EXIT_BAD_INPUT = 1, 2  # as `exmor run`'s (docs/session.md)


def refuse(text: str) -> NoReturn:
    """End `exmor gui` for bad arguments or files: the reason on stderr, status 2."""
    print(f"exmor gui: {text}", file=sys.stderr)
    raise SystemExit(EXIT_BAD_INPUT)


def give_up(window: MainWindow, text: str) -> NoReturn:
    """Refuse after the window was made: close it (the run, the link, its hold on the
    garbage collector) before the reason and status 2."""
    window.close_keeping_edits()
    refuse(text)


def make_window(args: argparse.Namespace) -> MainWindow:
    """The window with its host, connected and preset as the arguments say."""
    goal = None
    if getattr(args, "goal", None) is not None:  # an empty one is refused, not ignored
        try:
            goal = Goal.parse(args.goal)
        except ValueError as exc:
            refuse(f"--goal: {exc}")
    host = SessionHost(args.options or default_options_path(), runs_dir=default_runs_dir())
    window = MainWindow(host)
    picture = args.screenshot is not None
    if not picture:  # edits an earlier window could not save come back first
        window.editor.restore_unsaved()
    if picture:
        host.set_rate(None)  # a picture for the docs need not wait for real time
    errors: list[str] = []
    host.error.connect(errors.append)
    robot = getattr(args, "robot", None)
    if args.port:
        connected = host.connect_port(args.port, args.baud or host.options.link.baud,
                                      robot=robot)
    else:
        connected = host.connect_twin(args.world, robot=robot)
    host.error.disconnect(errors.append)
    if not connected and args.screenshot is not None:  # a picture of an error is no picture
        give_up(window, errors[-1] if errors else "no session could be made")
    if goal is not None:
        host.set_goal(goal)
    if getattr(args, "level", None):
        host.set_level(args.level)
    broken = None
    if getattr(args, "rules", None):
        level = host.experiment.level if host.experiment.level in ("avoid", "goal") else "avoid"
        outcome = host.set_rules_file(level, args.rules)
        problems = [outcome] if isinstance(outcome, str) else [d.render() for d in outcome
                                                                if d.is_error]
        if problems:
            if picture or not window.editor.show_file(level, args.rules):
                give_up(window, "\n".join(problems))
            broken = show_broken_rules(window, level, args.rules, problems)
    refused = host.goal_problem()  # the window shows it; a picture cannot wait for a click
    if refused is not None and args.screenshot is not None:
        give_up(window, f"--goal: {refused}")
    if args.screenshot is not None:
        host.set_max_time(args.run_for or 10.0)  # the run ends there: the picture is exact
        host.reset()
    if broken is not None and getattr(args, "start", False):
        window.status.set_error(f"not started: {broken}")
    elif getattr(args, "start", False) or picture:
        host.start()
    return window


def show_broken_rules(window: MainWindow, level: str, path: Path, problems: list[str]) -> str:
    """A rule file too broken to run, given on the command line: the window opens with it
    in the editor and its problems listed, so that the student can fix it there; the
    level keeps the rules it had. Returns what the status bar says."""
    count = len(problems)
    errors = f"{count} error{'s' * (count != 1)}"
    editor = window.editor
    if any(d.is_error for d in editor.diagnostics):
        editor.status.setText(f"{path.name} is not running: fix the {errors} listed above, "
                              f"then Apply (the {level} level runs its earlier rules until "
                              "then)")
    else:  # the editor shows the user's unsaved changes of it, offered back
        editor.status.setText(f"{path.name} on disk has {errors}; your unsaved changes of it "
                              "are shown: Apply or Save them")
    message = (f"{path.name} has {errors}: fix them in the Rules editor, then Apply\n"
               + "\n".join(problems))
    window.status.set_error(message)
    window.rules_dock.raise_()
    return message


def take_screenshot(app: QApplication, window: MainWindow, path, run_for: float) -> int:
    """Run until `run_for` seconds of the run's clock have passed, then save the window."""
    host = window.host
    deadline = time.monotonic() + 120  # never hang a docs build
    while time.monotonic() < deadline:
        app.processEvents()
        session = host.session
        if session is None or session.elapsed >= run_for or session.result is not None:
            break
        time.sleep(0.005)
    host.pause()
    for _ in range(10):  # let the view pull the last state
        app.processEvents()
        time.sleep(0.04)
    window.frame()
    ok = save_picture(window, path)
    window.close_keeping_edits()  # headless: nobody to answer a question
    if not ok:
        print(f"exmor gui: --screenshot {path}: the picture could not be saved",
              file=sys.stderr)
        return EXIT_FAILED
    return 0


def main(argv: list[str] | None = None) -> int:
    """Create the application and the window, run the event loop; the exit status."""
    parser = ExmorArgumentParser(prog="exmor gui", description="The ExmoR window.")
    add_arguments(parser)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if args.screenshot is not None and (problem := screenshot_problem(args.screenshot)):
        refuse(problem)
    if args.screenshot is not None:
        headless_if_no_display()
    elif QApplication.instance() is None and (problem := display_problem()) is not None:
        print(f"exmor gui: {problem}", file=sys.stderr)
        return EXIT_FAILED
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setApplicationName("ExmoR")
    window = make_window(args)
    window.show()
    if args.screenshot is not None:
        window.resize(1500, 920)
        return take_screenshot(app, window, args.screenshot, args.run_for or 10.0)
    # Ctrl-C in the terminal closes the window (and so stops the robot) like Quit does;
    # nobody may be looking at the window, so unsaved rules are kept for the next one.
    previous = signal.signal(signal.SIGINT, lambda *_: window.close_keeping_edits())
    ticker = QTimer()
    ticker.start(200)  # lets Python run its signal handlers while Qt waits
    ticker.timeout.connect(lambda: None)
    try:
        return app.exec()
    finally:
        ticker.stop()
        signal.signal(signal.SIGINT, previous)
