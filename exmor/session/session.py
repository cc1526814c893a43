"""A run: the link, the clock, the level stack and the log, driven tick by tick.

The session owns its state machine (idle, running, paused, stopping, finished) and has no
Qt in it. Each tick reads the sensors and the encoders, updates odometry, lets the arbiter
choose a command, and sends it. The loop around the ticks (loop.py) is the same for the
command line, on the main thread, and the window, on a worker thread; other threads send
it commands (commands.py). Beside the tick: the twin's truth (truth.py), the end-of-run
report (report.py), what a window draws (snapshots.py), the watchdog (watchdog.py), the
stalls (stalls.py), the exploration's sector log (sector_log.py); the states in state.py.
Every way a run ends sends `D,0,0`: arrival, the time limit, a stop request, Ctrl-C, an
exception in a user's controller, a lost link (where it still allows).
"""

from __future__ import annotations

import logging
import threading
import time
from pathlib import Path
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from exmor.behaviours.abilities import CorrectsPose, Finishes, Pictured, SteersGoal, every, first
from exmor.behaviours.arbitration import Arbiter, TickResult
from exmor.behaviours.command import STOP, MotionCommand, wheel_speeds
from exmor.behaviours.levels import GoalLevel, Level
from exmor.behaviours.odometry import Odometry
from exmor.behaviours.percept import Goal, Percept
from exmor.calibration import CalibrationProfile
from exmor.language.limits import OutputLimits
from exmor.khepera.errors import KheperaError, RobotReset
from exmor.session.loop_commands import (Command, SaveLog, SaveMap, SetGoal, SetMaxTime,
                                     SetOptions)
from exmor.session.link import Link
from exmor.session.loop import RunLoop
from exmor.session.options import Options
from exmor.session.records import Outcome, RunResult, TickRecord
from exmor.session.report import end_of_run
from exmor.session.runlog import LogWriteFailed, RunLog
from exmor.session.sector_log import SectorLog
from exmor.session.snapshots import SnapshotBoard
from exmor.session.stalls import StallRecorder
from exmor.session.state import SessionError, State
from exmor.session.truth import GroundTruth
from exmor.session.watchdog import SessionWatch, Watchdog

__all__ = ["Session", "SessionError", "State", "TickListener"]

log = logging.getLogger(__name__)

TickListener = Callable[[TickRecord], None]
C = TypeVar("C", bound=Command)


class Session:
    """One experiment on one link."""

    def __init__(
        self,
        link: Link,
        levels: Sequence[Level],
        *,
        options: Options,
        profile: CalibrationProfile,
        max_time: float | None = None,
        runlog: RunLog | None = None,
        controllers: dict[str, dict[str, Any]] | None = None,
        map_sink: Any = None,
        map_settings: Any = None,
    ) -> None:
        self.link = link
        self.robot = link.robot
        self.clock = link.clock
        self.levels = list(levels)
        self.arbiter = Arbiter(self.levels)
        self.options = options
        self.profile = profile
        self.max_time = max_time
        self.runlog = runlog
        self.controllers = controllers or {}
        self.map_sink = map_sink  # the map being built, when mapping is on
        self.map_settings = map_settings  # exmor.session.mapping.MapSettings
        self.truth = GroundTruth(link.twin)  # twin only: the true pose, path and contacts
        self.goal_level: GoalLevel | None = first(self.levels, GoalLevel)
        # A level that steers the goal level (exploration) makes its arrivals waypoints;
        # a level that finishes ends the run (exploration, wall following).
        self._goal_ends_run = self.goal_level is not None and \
            first(self.levels, SteersGoal) is None
        self._finishers: list[Finishes] = every(self.levels, Finishes)
        self._pose_fixers: list[CorrectsPose] = every(self.levels, CorrectsPose)
        self.pictured: Pictured | None = first(self.levels, Pictured)  # the exploration
        robot_options = options.robot
        self.limits: OutputLimits = options.output_limits()  # SetOptions renews it
        self.odometry = Odometry(robot_options.body().wheel_base,
                                 robot_options.profile.units.mm_per_pulse)
        self.state = State.IDLE
        self.listeners: list[TickListener] = []
        self.ticks = 0
        self.last: TickRecord | None = None
        self.result: RunResult | None = None
        self.command: MotionCommand = STOP  # the last command sent
        self._ambient: tuple[int, ...] = (0,) * 8
        self.stop_request: str | None = None
        self.stop_outcome = Outcome.STOPPED
        self.writing_results = False  # the run has ended and its files are being written:
        # a second signal must not cut them (exmor.commands.run.SignalStop)
        self.link_failed = False
        self.last_command_wall = time.monotonic()
        self._watchdog: Watchdog | None = None
        self._resets = getattr(self.robot, "resets", 0)
        self._lock = threading.RLock()  # one exchange at a time, whichever thread asks
        self.started_at = 0.0  # the run clock's time at the start
        self.started_wall = 0.0  # perf_counter at the start
        self.sector_log = SectorLog()  # the exploration's pictures, when they change
        self.stalls = StallRecorder(world=link.world)  # every level's stalls, in words
        self.loop = RunLoop(self)  # the one loop; it serves commands between ticks
        self.board: SnapshotBoard | None = None  # what a window draws (loop.publish())

    @property
    def start_world_pose(self) -> tuple[float, float, float] | None:
        """The twin's true start pose in the world (x, y mm, heading rad): the start frame's
        origin, for drawing the arena under the map (GroundTruth.start_world_pose)."""
        return self.truth.start_world_pose

    @property
    def true_path(self) -> Any:
        """The twin's true path in the start frame (empty on a real robot)."""
        return self.truth.path

    @property
    def explore_level(self) -> Any:
        """The level that draws its progress (the exploration), or None."""
        return self.pictured

    # -- live edits: commands, served between two ticks from whichever thread -------

    def set_goal(self, goal: Goal) -> None:
        """The goal level (if any) takes `goal` over from the next tick."""
        self.send(SetGoal(goal)).wait()

    def set_max_time(self, seconds: float | None) -> None:
        """Change the time limit, also while the run goes (commands.SetMaxTime)."""
        self.send(SetMaxTime(seconds)).wait()

    def note_program(self, level: str, text: str, source: str) -> None:
        """A level's program was swapped for `text` between two ticks (the window's Apply):
        the run log keeps it with the time from which it ran, so a replay shows the rule
        line the robot actually followed, not the file's."""
        if self.runlog is None:
            return
        since = self.last.time if self.last is not None else 0.0
        self.runlog.settings.setdefault("program_changes", []).append(
            {"after": since, "level": level, "file": source, "text": text})

    def apply_options(self, options: Options) -> list[str]:
        """Use new options where that is safe live; the problems (commands.SetOptions)."""
        return self.send(SetOptions(options)).wait()

    def save_log(self, path: str | Path) -> Path:
        """Copy the run log so far between two ticks (commands.SaveLog)."""
        return self.send(SaveLog(Path(path))).wait()

    def save_map(self, path: str | Path) -> None:
        """Write the map between two ticks (commands.SaveMap)."""
        self.send(SaveMap(Path(path))).wait()

    @property
    def goal(self) -> Goal | None:
        return self.goal_level.goal if self.goal_level is not None else None

    # -- state machine --------------------------------------------------------------

    def start(self) -> None:
        """Reset odometry (G,0,0) and begin; the start pose is the origin of the run."""
        if self.state not in (State.IDLE,):
            raise SessionError(f"cannot start a session that is {self.state.value}")
        try:
            with self._lock:
                self.robot.set_position(0, 0)
        except KheperaError as exc:  # no robot answers: the run ends before it began
            self.link_failed = True
            self.mark_start()
            self.state = State.RUNNING
            self.end(Outcome.ERROR, f"link failure: {exc}")
            raise SessionError(str(exc)) from exc
        self.odometry.reset((0, 0))
        self.mark_start()
        self.last_command_wall = time.monotonic()
        if hasattr(self.clock, "rate"):  # a purely simulated clock cannot stall a robot
            self._watchdog = Watchdog(SessionWatch(self), self.options.loop.watchdog)
        self.truth.begin()
        self.stalls.start = self.truth.start
        self.state = State.RUNNING

    def pause(self) -> None:
        """Stop the motors and hold; `resume()` goes on from the same pose."""
        with self._lock:  # waits for the tick in progress, then no tick can start
            if self.state is State.RUNNING:
                self.state = State.PAUSED
                self.halt()

    def resume(self) -> None:
        if self.state is State.PAUSED:
            self.state = State.RUNNING

    def request_stop(self, reason: str = "stopped by the user",
                     outcome: Outcome = Outcome.STOPPED) -> None:
        """End the run at the next tick boundary (safe from any thread); asked before the
        run starts, the run ends without a tick. `outcome` is INTERRUPTED for a signal."""
        self.stop_request = reason
        self.stop_outcome = outcome
        if self.state in (State.RUNNING, State.PAUSED):
            self.state = State.STOPPING

    @property
    def elapsed(self) -> float:
        return self.clock.now() - self.started_at if self.state is not State.IDLE else 0.0

    # -- one tick -------------------------------------------------------------------

    def step(self) -> TickRecord:
        """Sense, decide, act: one tick (also from PAUSED: a single step). On any failure
        the motors are stopped first."""
        record = self._step(from_loop=False)
        if record is None:
            raise SessionError("the run was stopped while the tick was deciding")
        return record

    def _step(self, *, from_loop: bool) -> TickRecord | None:
        if self.state is State.IDLE:
            self.start()
        if self.state in (State.FINISHED, State.STOPPING):
            raise SessionError(f"the run is {self.state.value}")
        try:
            with self._lock:
                # The loop re-checks under the lock: a pause or stop that came in while it
                # waited must win, or a D,l,r could follow the pause's D,0,0.
                if from_loop and self.state is not State.RUNNING:
                    return None
                percept = self._sense()
            # The levels and the user's controllers decide without the lock, so that the
            # stop button and the watchdog reach the robot even if a controller hangs.
            decision, arrived = self._decide(percept)
            with self._lock:
                if self.state in (State.STOPPING, State.FINISHED) or (
                        from_loop and self.state is not State.RUNNING):
                    return None  # stopped or paused meanwhile: their D,0,0 stands
                record = self._act(percept, decision, arrived)
        except KheperaError as exc:
            self.link_failed = True
            self.end(Outcome.ERROR, f"link failure: {exc}")
            raise SessionError(str(exc)) from exc
        except LogWriteFailed as exc:  # a full disk: stop rather than drive on unrecorded
            self.end(Outcome.ERROR, f"the run log could not be written: {exc}")
            raise SessionError(str(exc)) from exc
        except Exception as exc:  # a user's controller or level failed
            self.end(Outcome.ERROR, f"{type(exc).__name__} in the control loop: {exc}")
            raise SessionError(f"the control loop failed: {exc}") from exc
        for listener in self.listeners:
            listener(record)
        return record

    def _sense(self) -> Percept:
        robot = self.robot
        raw = robot.proximity()
        every = self.options.loop.ambient_every
        if every and self.ticks % every == 0:
            self._ambient = robot.ambient()
        counts = robot.position()
        resets = getattr(robot, "resets", 0)
        if resets > self._resets:  # the counters restarted from zero: the pose is lost
            self._resets = resets
            raise RobotReset()
        pose = self.odometry.update(counts)
        now = self.clock.now() - self.started_at
        return Percept(now, raw, self._ambient, self.profile.distances(raw), pose,
                       self.command, self.goal)

    def _decide(self, percept: Percept) -> tuple[TickResult, bool]:
        arrived = self._goal_ends_run and self.goal_level.arrived(percept)
        if arrived:
            return TickResult(STOP, "goal", "arrived", (), {}), True
        return self.arbiter.tick(percept), False

    def _act(self, percept: Percept, decision: TickResult, arrived: bool) -> TickRecord:
        limits = self.limits
        wheels = wheel_speeds(decision.command, limits.wheel_base, limits.speed_limit,
                              limits.wheel_units)
        self.robot.set_speed(*wheels)
        self.last_command_wall = time.monotonic()
        self.command = decision.command
        self._correct_pose()
        true_pose = self.truth.observe()
        now = percept.time
        record = TickRecord(self.ticks, now, percept.raw, percept.distances, self._ambient,
                            percept.pose, true_pose, decision.command, wheels, decision.level,
                            decision.fired, decision.visited, goal=percept.goal,
                            percept=percept)
        target = None  # the stall detector's progress: getting nearer the goal
        if self._goal_ends_run and self.goal_level is not None:
            target = self.goal_level.pursuing
        record = self.stalls.watch(record, target)
        self.ticks += 1
        self.last = record
        if self.runlog is not None:
            self.runlog.write(record)
            self.sector_log.write(self.runlog, self.pictured, now)
        finished = next((lv for lv in self._finishers if lv.finished is not None), None)
        if arrived:
            self.end(Outcome.GOAL_REACHED, "the goal was reached")
        elif finished is not None:
            self.end(Outcome(finished.finish_outcome), finished.finished)
        elif self.max_time is not None and now >= self.max_time:
            self.end(Outcome.TIME_LIMIT, f"the time limit of {self.max_time:g} s was reached")
        return record

    def _correct_pose(self) -> None:
        """The exploration found its odometry ran on while the robot pushed: back to where
        it was (docs/explore.md, *Pushing, the odometry is taken back*)."""
        for level in self._pose_fixers:
            if level.pose_correction is not None:
                self.odometry.correct(level.pose_correction)
                level.pose_correction = None

    # -- whole runs -----------------------------------------------------------------

    def run(self, max_ticks: int | None = None) -> RunResult:
        """Tick until the run ends (goal, time limit, stop request, failure, Ctrl-C), on
        this thread, serving commands between ticks (exmor.session.loop.RunLoop.run)."""
        return self.loop.run(max_ticks)

    def send(self, command: C) -> C:
        """Have `command` served between two ticks (at once when no loop runs)."""
        self.loop.send(command)
        return command

    def tick_in_loop(self) -> TickRecord | None:
        """One tick of the loop: none (None) when a pause or stop came in meanwhile."""
        return self._step(from_loop=True)

    def stop(self, reason: str = "stopped by the user") -> None:
        """End the run and stop the motors now, from any thread: not queued behind the
        tick in progress (that tick then sends nothing); the loop ends at its boundary."""
        if self.state in (State.RUNNING, State.PAUSED):
            self.request_stop(reason)  # no further tick starts after the current one
        self.halt()  # also when idle or ended: a stop is never harmful

    def mark_start(self) -> None:
        """The run's clocks start now (a run that ends before its first tick)."""
        self.started_at, self.started_wall = self.clock.now(), time.perf_counter()

    def halt(self) -> bool:
        """D,0,0 at once (after the exchange in progress) if the link allows; never raises.
        True when the robot confirmed it; a failure is logged.

        The window's stop button calls it beside `request_stop()`, so that the motors stop
        even before the loop reaches its next tick boundary."""
        problem = self.send_stop()
        if problem is not None:
            log.warning("could not stop the motors: %s", problem)
        return problem is None

    def send_stop(self) -> str | None:
        """D,0,0; None when the robot confirmed it, else why not (not logged). A second
        Ctrl-C while the reply is awaited gives up waiting, as the user asked."""
        problem = None
        try:
            with self._lock:
                if self.robot.connected:
                    self.robot.stop()
                else:
                    problem = "the link is closed"
        except KheperaError as exc:
            problem = str(exc)
        except KeyboardInterrupt:
            problem = "Ctrl-C while waiting for the robot to confirm 'D,0,0' (it was sent)"
        self.command = STOP
        return problem

    def end(self, outcome: Outcome, message: str) -> None:
        """The run ends: the motors stop, the result and the log are written (once)."""
        if self.state is State.FINISHED:
            return
        if self._watchdog is not None:
            self._watchdog.close()
        self.halt()
        self.writing_results = True
        self.state = State.FINISHED
        self.result = end_of_run(self, outcome, message)
        if self.runlog is not None:
            self.runlog.finish(self.result)

    def close(self) -> None:
        """End the run if it still goes, then stop the motors and close the link."""
        if self.state is not State.FINISHED:
            self.end(Outcome.STOPPED, "the session was closed")
        self.writing_results = False  # a second Ctrl-C may cut the last wait for the robot
        try:
            self.link.close()
        except KeyboardInterrupt:  # the port is closed all the same
            log.warning("stopped waiting for the robot while closing the link")
        finally:
            self.writing_results = True

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
