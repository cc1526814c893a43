"""The window's one handle on the core: what the user chose, the session built from it.

Widgets get a `SessionHost` injected and never build sessions themselves. The host keeps
the user's choices (link, level, rule files, goal, options, the twin's speed) across
resets, builds each session with the core's `build_session`, runs it through a
`SessionRunner` and tells the widgets by signals when a new session replaces the old one.
All control logic stays in the core: the host only forwards.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from collections.abc import Callable
from pathlib import Path
from typing import Any

from PySide6.QtCore import QObject, Signal

from exmor.behaviours.percept import Goal
from exmor.clock import PacedClock
from exmor.language_registry import language_of
from exmor.session.loop_commands import Command, NotServed, SetMaxTime, SetOptions
from exmor.session.experiment import (Experiment, ExperimentError, build_session,
                                      calibration_mismatch)
from exmor.session.mapping import MapSettings
from exmor.session.options import Options, OptionsError, load_options, save_options
from exmor.session.robot_choice import choose_robot
from exmor.session.run_folder import KEEP, new_log_path, prune
from exmor.session.session import Session, State
from exmor.gui.host_controllers import HostControllers
from exmor.gui.host_goal import HostGoal
from exmor.gui.previous_run import PreviousRun, previous_run
from exmor.gui.runner import SessionRunner, Snapshot

DEFAULT_GOAL = Goal(300.0, -200.0)
"""Where the goal starts before the user sets one: 300 mm ahead, 200 mm to the right."""
ENDED_BY_RESET = "reset by the user"
REPLACED_BY_CONNECT = "ended by connecting to another world or robot"
"""Why a run that was still going ended (its result and log say so)."""


@dataclass
class Choices:
    """What the user chose; it survives resets and reconnections."""

    experiment: Experiment = field(default_factory=lambda: Experiment(
        level="forward", max_time=None, goal=DEFAULT_GOAL))
    rate: float | None = 1.0  # the twin's speed: 1, 2, 10, None = as fast as possible
    applied: dict[str, tuple[str, str]] = field(default_factory=dict)  # level: (text, source)


class SessionHost(HostControllers, HostGoal, QObject):
    """Builds, runs and replaces sessions for the window (GUI thread only); its parts: the
    controllers (host_controllers.py) and the goal (host_goal.py)."""

    session_changed = Signal()  # a new session (or none) replaced the old one
    message = Signal(str)  # something the status bar should say
    error = Signal(str)  # something that went wrong, for the status bar and dialogs
    session_failed = Signal(str)  # no session could be made (a link, a file)
    rules_changed = Signal(str)  # a level's rule file or applied text changed
    options_changed = Signal()
    goal_changed = Signal()
    rate_changed = Signal(object)  # the twin's speed (a float, or None: as fast as possible)
    commanded = Signal()  # start, pause, step or stop was asked: redraw the controls now
    previous_run_changed = Signal()  # the run kept to compare with changed (or was forgotten)

    def __init__(self, options_path: Path | None = None, parent: QObject | None = None, *,
                 runs_dir: Path | None = None) -> None:
        super().__init__(parent)
        self.options_path = options_path
        self.runs_dir = runs_dir  # each session's log is streamed there (None: no logs)
        self.choices = Choices()
        self._session: Session | None = None
        self._runner: SessionRunner | None = None
        self._clock: PacedClock | None = None
        self.built: Experiment | None = None  # what the current session was built from
        self.previous_run: PreviousRun | None = None  # the run a new session replaced
        if options_path is not None:
            try:
                options = load_options(options_path, missing_ok=True)
            except OptionsError as exc:
                self._pending_error = str(exc)
                options = Options()
            else:
                self._pending_error = None
            self._set_experiment(options=options, options_path=options_path)
        else:
            self._pending_error = None

    # -- what there is --------------------------------------------------------------

    @property
    def session(self) -> Session | None:
        return self._session

    @property
    def runner(self) -> SessionRunner | None:
        return self._runner

    @property
    def experiment(self) -> Experiment:
        return self.choices.experiment

    @property
    def options(self) -> Options:
        return self.choices.experiment.options

    @property
    def on_twin(self) -> bool:
        return self._session is not None and self._session.link.twin is not None

    @property
    def paced(self) -> bool:
        """Whether the twin's speed can be changed (the twin on our own paced clock)."""
        return self._clock is not None and self._session is not None

    @property
    def free_running(self) -> bool:
        """Whether the twin runs as fast as it can right now (the window then draws less
        often, so as not to take the loop's time)."""
        return self.paced and self.choices.rate is None and self.state() is State.RUNNING

    def state(self) -> State | None:
        return None if self._session is None else self._session.state

    def snapshot(self) -> Snapshot | None:
        return None if self._runner is None else self._runner.snapshot()

    def startup_problem(self) -> str | None:
        """Why the options file could not be used at start (then defaults are used)."""
        return self._pending_error

    # -- connecting and resetting ---------------------------------------------------

    def connect_twin(self, world: Path | None = None, *, seed: int | None = None,
                     ideal: bool | None = None, robot: str | None = None) -> bool:
        """The twin of `robot` (None: the options' robot.model) in `world` (None: the
        built-in box); True when the session was made."""
        exp = self.experiment
        self._set_experiment(world=world, port=None,
                             seed=exp.seed if seed is None else seed,
                             ideal=exp.ideal if ideal is None else ideal,
                             options=choose_robot(self.options, robot))
        return self.reset(REPLACED_BY_CONNECT)

    def connect_port(self, device: str, baud: int, *, robot: str | None = None) -> bool:
        """`robot` (None: the options' robot.model) on `device` (or any URL) at `baud`;
        True when the session was made."""
        options = choose_robot(self.options, robot)
        try:
            options = options.replace(link=options.link.replace(baud=baud))
        except OptionsError as exc:
            self.error.emit(str(exc))
            return False
        self._set_experiment(world=None, port=device, options=options)
        return self.reset(REPLACED_BY_CONNECT)

    def reset(self, reason: str = ENDED_BY_RESET) -> bool:
        """End the current session and build a new one: the robot back at the start. A run
        still going ends with `reason`."""
        self._close_session(reason)
        exp = self.experiment
        if exp.level != "goal":
            exp = exp.with_(goal=None)
        self._clock = PacedClock(self.choices.rate) if exp.port is None else None
        log_problem = None
        if self.runs_dir is not None:
            try:
                self.runs_dir.mkdir(parents=True, exist_ok=True)
                prune(self.runs_dir, KEEP - 1)
                exp = exp.with_(log_path=new_log_path(self.runs_dir))
            except OSError as exc:
                log_problem = (f"{self.runs_dir}: cannot keep run logs there "
                               f"({exc.strerror or exc}); this run is not logged")
        try:  # a refused goal still gives a session (the arena to click a new goal in)
            session = build_session(exp, clock=self._clock, check_goal=False)
        except ExperimentError as exc:
            self._clock = None
            self.session_changed.emit()
            self.error.emit(str(exc))
            self.session_failed.emit(str(exc))
            return False
        self._session = session
        self.built = exp  # the experiment this session was built from (for its bundle)
        problems = self._install_extras(session)
        self._runner = SessionRunner(session)
        self.session_changed.emit()
        self.message.emit(f"connected: {session.link.description}")
        if (mismatch := calibration_mismatch(session)) is not None:
            self.error.emit(f"warning: {mismatch}")  # stays in the status bar, in full
        if log_problem:
            problems.insert(0, log_problem)
        for problem in problems:
            self.error.emit(problem)
        if (refused := self.goal_problem()) is not None:
            self.error.emit(f"{refused}; set another goal before starting")
        return True

    def _install_extras(self, session: Session) -> list[str]:
        """The texts the user applied in the editor, so that a reset keeps them. Returns
        the problems."""
        problems = []
        for name, (text, source) in self.choices.applied.items():
            controller = self.controller(name)
            if controller is not None:
                errors = [d for d in controller.slot.replace(text, source) if d.is_error]
                problems += [d.render() for d in errors[:1]]
        return problems

    def _close_session(self, reason: str = "the window was closed") -> None:
        if self._runner is not None:
            self._runner.close(reason)
            kept = previous_run(self._session, self._runner.snapshot(), self.built,
                                set(self.choices.applied))
            if kept is not None:
                self.previous_run = kept
                self.previous_run_changed.emit()
        elif self._session is not None:
            self._session.close()
        self._session = None
        self._runner = None

    def forget_previous_run(self) -> None:
        """Clear the previous run from the map (the user asked)."""
        if self.previous_run is not None:
            self.previous_run = None
            self.previous_run_changed.emit()

    def close(self) -> None:
        """Stop the run and the motors and close the link (the window is closing)."""
        self._close_session()

    def export_experiment(self, path: Path) -> Path:
        """The bundle of the finished run (exmor run --bundle's zip), with any edit that
        was applied in place of its file. ValueError while no run has ended."""
        from exmor.session.bundle import map_png_bytes, write_bundle

        session = self._session
        if session is None or session.result is None:
            raise ValueError("no run has ended yet: stop the run first, then export it")
        texts = {level: (text, language_of(source).suffix)
                 for level, (text, source) in self.choices.applied.items()}
        return write_bundle(path, self.built, session.result, map_png=map_png_bytes(session),
                            texts=texts)

    # -- running --------------------------------------------------------------------

    def start(self) -> None:
        self._go(lambda runner: runner.start())

    def pause(self) -> None:
        if self._runner is not None:
            self._runner.pause()
            self.commanded.emit()

    def step(self) -> None:
        self._go(lambda runner: runner.step())

    def _go(self, how: Callable[[SessionRunner], None]) -> None:
        """Start or step: a run that has ended is reset first (a new session, whose runner
        then goes), unless the twin refuses its goal."""
        if self._runner is None:
            return
        if self._session.state is State.FINISHED:
            if not self.reset():
                return
        if self._refuse_start():
            return
        how(self._runner)
        self.commanded.emit()

    def _refuse_start(self) -> bool:
        """A run that has not begun does not begin towards a goal the twin refuses."""
        if self._session.state is not State.IDLE:
            return False
        refused = self.goal_problem()
        if refused is not None:
            self.error.emit(f"not started: {refused}")
        return refused is not None

    def stop(self) -> None:
        if self._runner is not None:
            self._runner.stop()
            self.commanded.emit()

    def set_rate(self, rate: float | None) -> None:
        """The twin's speed, changed live: 1 real time, 2, 10, None as fast as possible."""
        changed = rate != self.choices.rate
        self.choices.rate = rate
        if self._clock is not None:
            self._clock.rate = rate
        if changed:
            self.rate_changed.emit(rate)

    # -- levels, map, time limit ------------------------------------------------------

    def set_level(self, level: str) -> bool:
        """Choose the level to run; it takes a new session, so not while a run goes."""
        if level == self.experiment.level:
            return True
        if self.state() in (State.RUNNING, State.PAUSED, State.STOPPING):
            self.error.emit("stop the run before changing the level")
            return False
        self._set_experiment(level=level)
        return self.reset()

    def set_mapping(self, method: str | None) -> bool:
        """Build a grid map with `method` while the run goes (None: no map); a new session.
        The method becomes the options' [map] method (saved); the rest of the map's
        settings come from there too."""
        current = self.experiment.map.method if self.experiment.map else None
        if method == current:
            return True
        if self.state() in (State.RUNNING, State.PAUSED, State.STOPPING):
            self.error.emit("stop the run before changing the map")
            return False
        if method is not None and method != self.options.map.method:
            options = self.options
            self.apply_options(options.replace(map=options.map.replace(method=method)))
        self._set_experiment(map=MapSettings.from_options(self.options.map)
                             if method else None)
        return self.reset()

    def set_max_time(self, seconds: float | None) -> None:
        """The time limit (None: until stopped), of the run going on too: a student who
        types a limit while the robot runs expects this run to end there. A run that has
        ended keeps its limit; the next one gets the new one."""
        self._set_experiment(max_time=seconds)
        session = self._session
        if session is None:
            return
        state = session.state
        if state is State.FINISHED:
            self.message.emit(f"{_limit_text(seconds)}: from the next run on")
            return
        self._ask(SetMaxTime(seconds))
        if self.built is not None:  # the run's bundle says the limit that applied
            self.built = self.built.with_(max_time=seconds)
        if state is State.IDLE:
            return
        ran = session.last.time if session.last is not None else 0.0
        if seconds is None:
            self.message.emit("no time limit: this run goes on until you stop it")
        elif seconds <= ran:
            self.message.emit(f"{_limit_text(seconds)}: this run has already run {ran:.1f} s, "
                              "so it ends at its next tick")
        else:
            self.message.emit(f"{_limit_text(seconds)}: this run ends at {seconds:g} s "
                              f"({seconds - ran:.1f} s from now)")

    # -- options --------------------------------------------------------------------

    def apply_options(self, options: Options, *, save: bool = True) -> list[str]:
        """Use new options: saved to the options file, applied live where the core
        allows (named values, goal tolerances, forward speed, speed limit), the rest at
        the next reset. Returns the problems (empty when all went well)."""
        problems: list[str] = []
        old = self.options
        self._set_experiment(options=options)
        if self.experiment.map is not None and old.map != options.map:
            self._set_experiment(map=MapSettings.from_options(options.map))
        if save and self.options_path is not None:
            try:
                save_options(self.options_path, options)
            except OSError as exc:
                problems.append(f"{self.options_path}: cannot save: {exc.strerror or exc}")
        session = self._session
        if session is not None:
            problems += self._ask(SetOptions(options)) or []
            later = [t for t in ("robot", "link", "loop", "sensors", "map")
                     if getattr(old, t) != getattr(options, t)]
            if later:
                self.message.emit(f"{', '.join(later)} settings take effect at the next reset")
        self.options_changed.emit()
        return problems

    def _ask(self, command: Command) -> Any:
        """Have the session's loop serve `command` between two ticks (at once while no
        loop runs); None, and the window says why, when the loop does not come round."""
        try:
            return self._runner.ask(command)
        except NotServed as exc:
            self.error.emit(str(exc))
            return None

    def _set_experiment(self, **changes: object) -> None:
        self.choices.experiment = dataclasses.replace(self.choices.experiment, **changes)


def _limit_text(seconds: float | None) -> str:
    return "no time limit" if seconds is None else f"time limit {seconds:g} s"
