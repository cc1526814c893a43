"""What another thread may ask of a running session, served by its loop between two ticks.

The window's thread never touches a session that ticks on its worker thread: it sends one
of these commands (`Session.send`) and the loop serves it at its next tick boundary, so no
command lands in the middle of a tick (a pause's `D,0,0` can never be followed by the
tick's `D,l,r`) and the loop never waits for the window. When no loop runs (before the
start, after the end) the command is served at once on the sender's thread. A sender that
needs the answer (the diagnostics of new rules, the saved file) waits for it.

A stop is not queued behind a tick: `Session.stop` sends `D,0,0` at once and the loop ends
at its next boundary.
"""

from __future__ import annotations

import queue
import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from exmor.behaviours.abilities import renamable_slots
from exmor.behaviours.levels import ForwardLevel, GoalLevel
from exmor.behaviours.percept import Goal

if TYPE_CHECKING:
    from exmor.session.options import Options
    from exmor.session.session import Session


class NotServed(TimeoutError):
    """The loop did not reach a tick boundary in time (a controller hangs?); the command
    stays queued and is served when it does."""


@dataclass(eq=False)
class Command:
    """One request; `wait()` gives its answer once the loop has served it."""

    _done: threading.Event = field(default_factory=threading.Event, init=False, repr=False)
    _answer: Any = field(default=None, init=False, repr=False)
    _failure: BaseException | None = field(default=None, init=False, repr=False)

    def apply(self, session: Session) -> Any:
        """Do it (on the loop's thread, between two ticks); the answer for `wait()`."""
        raise NotImplementedError

    def serve(self, session: Session) -> None:
        try:
            self._answer = self.apply(session)
        except Exception as exc:  # handed to the sender, who asked
            self._failure = exc
        finally:
            self._done.set()

    def wait(self, timeout: float | None = None) -> Any:
        """The answer (or the exception `apply` raised); NotServed after `timeout` s."""
        if not self._done.wait(timeout):
            raise NotServed(f"the control loop did not reach a tick boundary within "
                            f"{timeout:g} s (a controller hangs?); {type(self).__name__} "
                            "waits for it")
        if self._failure is not None:
            raise self._failure
        return self._answer


@dataclass(eq=False)
class Pause(Command):
    def apply(self, session: Session) -> None:
        session.pause()


@dataclass(eq=False)
class Resume(Command):
    def apply(self, session: Session) -> None:
        session.resume()
        if session.board is not None:  # a pause is not part of the loop rate
            session.board.forget_rates()


@dataclass(eq=False)
class Step(Command):
    """One tick from a pause, then the motors stop again (ignored unless paused)."""

    def apply(self, session: Session) -> None:
        session.loop.single_step()


@dataclass(eq=False)
class ApplyRules(Command):
    """Swap a controller's program for `text` (only when it has no errors); the answer is
    the diagnostics. With a `level`, the run log notes the change under that level."""

    controller: Any
    text: str
    source: str
    level: str | None = None

    def apply(self, session: Session) -> list:
        diagnostics = self.controller.slot.replace(self.text, self.source)
        if not any(d.is_error for d in diagnostics):
            self.controller.name = Path(self.source).name
            if self.level is not None:
                session.note_program(self.level, self.text, self.source)
        return diagnostics


@dataclass(eq=False)
class SetGoal(Command):
    """The goal level (if any) takes `goal` over from the next tick."""

    goal: Goal

    def apply(self, session: Session) -> None:
        if session.goal_level is not None:
            session.goal_level.goal = self.goal


@dataclass(eq=False)
class SetOptions(Command):
    """New options where they are safe live; the answer is the problems."""

    options: Options

    def apply(self, session: Session) -> list[str]:
        """Named values (the programs are re-bound to them), goal tolerances, the forward
        speed and the motor limits. The robot's geometry, the link, the loop, the sensors
        and the map stay as the session was built. The problems are e.g. a program that
        needs a name the new values lack (that program keeps its old values)."""
        options = self.options
        problems: list[str] = []
        for slot in renamable_slots(session.levels):
            problems += [d.render() for d in slot.set_names(options.names)]
        for level in session.levels:
            if isinstance(level, GoalLevel):
                level.distance_tolerance = options.goal.distance_tolerance
                level.heading_tolerance = options.goal.heading_tolerance
                if level.escape is not None:
                    level.escape.enabled = options.goal.escape
            elif isinstance(level, ForwardLevel):
                level.speed = options.forward_speed_mm_s()
        # the loop reads the motor limits from here every tick
        session.options = session.options.replace(motor=options.motor, names=options.names,
                                                  goal=options.goal)
        session.limits = session.options.output_limits()
        return problems


@dataclass(eq=False)
class SetMaxTime(Command):
    """A new time limit, also while the run goes (None: until stopped): every tick checks
    the limit as it is then, so a limit already passed ends the run at the next tick. The
    run log's settings record the limit that applied."""

    seconds: float | None

    def apply(self, session: Session) -> None:
        session.max_time = self.seconds
        if session.runlog is not None:
            session.runlog.settings["max_time"] = self.seconds


@dataclass(eq=False)
class SaveLog(Command):
    """A copy of the run log so far (CSV and JSON sidecar); the answer is its path.
    ValueError when the run keeps no log, OSError when the copy cannot be written."""

    path: Path

    def apply(self, session: Session) -> Path:
        if session.runlog is None:
            raise ValueError("this run keeps no log")
        return session.runlog.save_copy(self.path)


@dataclass(eq=False)
class SaveMap(Command):
    """The map as .png, .pgm + .yaml or .npz; ValueError for other names or when the run
    builds no map, OSError when the file cannot be written."""

    path: Path

    def apply(self, session: Session) -> None:
        from exmor.maps.export import save_map

        sink = session.map_sink
        if sink is None:
            raise ValueError("this run builds no map")
        with sink.lock:  # the map has a lock of its own (updated while levels decide)
            save_map(self.path, sink.grid_map, sink.path_xy)


class Inbox:
    """The loop's queue of commands. `put` is safe from any thread, even from a signal
    handler (a `queue.SimpleQueue` is reentrant there); `take` and `wait` are for the
    loop's thread only."""

    def __init__(self) -> None:
        self._queue: queue.SimpleQueue[Command] = queue.SimpleQueue()
        self._next: Command | None = None  # taken by `wait`, served next

    def put(self, command: Command) -> None:
        self._queue.put(command)

    def take(self) -> Command | None:
        """The next command, or None at once when none is waiting."""
        command, self._next = self._next, None
        if command is not None or self._queue.empty():  # empty: every tick, no exception
            return command
        try:
            return self._queue.get_nowait()
        except queue.Empty:
            return None

    def wait(self, timeout: float) -> None:
        """Return when a command is waiting, or after `timeout` s of wall time."""
        if self._next is None:
            try:
                self._next = self._queue.get(timeout=timeout)
            except queue.Empty:
                pass
