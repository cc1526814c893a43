"""`exmor run`: one experiment, headless, with an optional log and a JSON summary."""

from __future__ import annotations

import argparse
import json
import shutil
import signal
import sys
import tempfile
from pathlib import Path
from typing import Any, TextIO

from exmor.commands import SUMMARIES
from exmor.behaviours.levels import LEVEL_ORDER
from exmor.behaviours.percept import Goal
from exmor.coordinate_options import finite_number, whole_number
from exmor.file_options import file_name, output_file
from exmor.maps import METHODS, STORAGES
from exmor.session.experiment import (DEFAULT_MAX_TIME, Experiment, ExperimentError,
                                      build_session, calibration_mismatch, goal_at_start)
from exmor.session.bundle import map_png_bytes, read_bundle, write_bundle
from exmor.session.mapping import MapSettings
from exmor.session.options import OptionsError, Options, default_options_path, load_options
from exmor.file_kinds import (BUNDLE, MAPS, ROS_MAP_DESCRIPTION, RUN_LOG, RUN_LOG_SIDECAR,
                              SECTOR_LOG)
from exmor.output_places import (OutputPlace, OutputPlaceError, check_places, derived,
                                 holds_earlier_output)
from exmor.session.records import Outcome, RunResult, pose_json
from exmor.session.robot_choice import add_robot_option, choose_robot
from exmor.session.runlog import sectors_path, write_problem

EXIT_DONE, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
# A run ended by a signal exits 128 + its number, as shells report it: 130 for Ctrl-C
# (SIGINT), 143 for SIGTERM, so that a script can tell a stopped run from a finished one.
EXIT_INTERRUPTED = 128 + signal.SIGINT
STOP_SIGNALS = {signal.SIGINT: "Ctrl-C (SIGINT) stopped the run",
                signal.SIGTERM: "SIGTERM stopped the run"}


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "run", help=SUMMARIES["run"],
        description="Run one experiment without the window. Exit status: 0 when the run "
                    "completed (whatever its outcome), 1 when it failed (link lost, a "
                    "controller error), 2 for bad arguments or files, 130 when Ctrl-C "
                    "(143 when SIGTERM) stopped it; the motors are stopped and the log "
                    "finished in every case.")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--world", type=file_name, help="world TOML file: run on the twin "
                       "(default: the built-in open arena for the goal level, the built-in "
                       "empty box for the others)")
    where.add_argument("--port", help="a robot's serial device, or a ksim:// URL")
    add_robot_option(p, "driven, on the twin or on the port")
    p.add_argument("--seed", type=whole_number(0, "a seed"), default=0,
                   help="seed of the twin's noise (default 0)")
    p.add_argument("--ideal", action="store_true", help="switch the twin's noise off")
    p.add_argument("--level", choices=LEVEL_ORDER, default=None,
                   help="the level to run, with all below it (default: goal when a goal is "
                        "given, else forward)")
    p.add_argument("--avoid", type=file_name, help="rule file (.rules) or fuzzy controller (.fcl) "
                   "for the avoid level, or the name of a controller a plugin registered")
    p.add_argument("--forward", type=file_name, metavar="FILE",
                   help="rule file or fuzzy controller (.fcl) for the forward level (e.g. a "
                   "wall follower); default: drive straight")
    p.add_argument("--goal-controller", type=file_name,
                   help="rule file or fuzzy controller (.fcl) for the goal level, or a "
                   "registered controller's name")
    p.add_argument("--add-level", action="append", default=[], metavar="NAME",
                   help="a level a plugin registered, stacked on top (may be repeated)")
    p.add_argument("--goal", help="X,Y[,HEADING]: mm ahead, mm to the left of the start, and "
                   "the heading at the goal in degrees counter-clockwise")
    p.add_argument("--no-escape", action="store_true",
                   help="the goal level never follows an obstacle's outline when it is stuck, "
                   "nor passes the avoid level near a goal beside a wall (sets the "
                   "options' goal.escape = false for this run)")
    p.add_argument("--max-time", type=finite_number,
                   help=f"seconds (simulated on the twin; default {DEFAULT_MAX_TIME:g}; the "
                   "explore level: none, it gives up after the options' explore.time_limit)")
    m = p.add_argument_group("mapping (level 3; runs with any level from forward up)")
    m.add_argument("--map", choices=METHODS, help="build a grid map with this method")
    m.add_argument("--map-storage", choices=STORAGES,
                   help="static (a fixed extent) or dynamic (grows); default: the options "
                   "file's [map], else dynamic")
    m.add_argument("--map-sensors",
                   help="the sensors that feed the map, like 0,1,2,3,4,5; default: the "
                   "options file's [map], else 0..5")
    m.add_argument("--cell", type=finite_number,
                   help="cell size in mm; default: the options file's [map], else 5")
    m.add_argument("--map-out", type=output_file,
                   help="save the map: .png (a picture), .pgm (+ .yaml for ROS) or .npz")
    p.add_argument("--options", type=file_name, help="options file (default: the one in your "
                   f"config folder, {default_options_path()}, if it exists)")
    p.add_argument("--log", type=output_file,
                   help="CSV log, one row per tick (+ a JSON beside it)")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument("--bundle", type=output_file, metavar="OUT.zip",
                   help="after the run, write one zip with the world, seed, options, "
                   "controller files, calibration, the log, the map and a summary")
    p.add_argument("--from", dest="from_bundle", type=file_name, metavar="BUNDLE.zip",
                   help="run the experiment of a bundle again (its world, seed, options and "
                   "files; the other experiment flags are ignored)")
    p.set_defaults(func=run_command)


def read_options(path: Path | None) -> tuple[Options, Path | None]:
    """The options file named, else the user's default one if it exists, else defaults."""
    if path is None:
        default = default_options_path()
        if not default.exists():
            return Options(), None
        path = default
    return load_options(path), path


def experiment_from_args(args: argparse.Namespace) -> Experiment:
    """Raise ExperimentError (or OptionsError) with a message fit for stderr."""
    goal = None
    if args.goal is not None:  # (an empty one, a shell variable never set, is refused)
        try:
            goal = Goal.parse(args.goal)
        except ValueError as exc:
            raise ExperimentError(f"--goal: {exc}") from None
    level = args.level or ("goal" if goal is not None else "forward")
    if args.max_time is not None and args.max_time <= 0:
        raise ExperimentError("--max-time must be a positive number of seconds")
    options, options_path = read_options(args.options)
    options = choose_robot(options, getattr(args, "robot", None))
    if getattr(args, "no_escape", False):
        options = options.replace(goal=options.goal.replace(escape=False))
    map_settings = None
    shaping = [flag for flag, value in (("--map-sensors", args.map_sensors), ("--cell", args.cell),
                                        ("--map-storage", args.map_storage)) if value is not None]
    if shaping and not (args.map or args.map_out or level in ("map", "explore")):
        verb = "say" if len(shaping) > 1 else "says"
        raise ExperimentError(f"{', '.join(shaping)} {verb} how the map is built, but this run "
                              f"builds none (level {level}): add --map METHOD, or run the "
                              "map or explore level")
    if args.map or args.map_out or level in ("map", "explore"):
        sensors = None
        if args.map_sensors is not None:
            try:
                sensors = tuple(int(s) for s in args.map_sensors.split(","))
            except ValueError:
                raise ExperimentError(f"--map-sensors: expected sensor numbers like 0,1,2, "
                                      f"got {args.map_sensors!r}") from None
        if sensors is not None and not all(0 <= s <= 7 for s in sensors):
            raise ExperimentError(f"--map-sensors: the sensors are 0..7, got {args.map_sensors}")
        if args.cell is not None and not 0.5 <= args.cell <= 100:
            raise ExperimentError(f"--cell: the cell size must be 0.5..100 mm, got {args.cell:g}")
        try:
            map_settings = MapSettings.from_options(
                options.map, method=args.map, storage=args.map_storage, cell=args.cell,
                sensors=sensors, out=args.map_out)
        except ValueError as exc:
            raise ExperimentError(str(exc)) from None
    return Experiment(level=level, world=args.world, port=args.port, seed=args.seed,
                      ideal=args.ideal, avoid_file=args.avoid, forward_file=args.forward,
                      goal_file=args.goal_controller,
                      goal=goal, plugin_levels=tuple(args.add_level), map=map_settings,
                      max_time=args.max_time if args.max_time is not None else
                      (None if level == "explore" else DEFAULT_MAX_TIME), options=options,
                      options_path=options_path, log_path=args.log)


def run_command(args: argparse.Namespace, out: TextIO | None = None,
                err: TextIO | None = None) -> int:
    out = out or sys.stdout
    err = err or sys.stderr
    with SignalStop() as signals, \
            tempfile.TemporaryDirectory(prefix="exmor-run-") as scratch:
        try:
            return _run(args, out, err, Path(scratch), signals)
        except KeyboardInterrupt:  # a second signal before the session existed
            first = signals.received[0] if signals.received else signal.SIGINT
            where = (" while starting; nothing ran" if signals.session is None
                     else "; what was being written may be incomplete")
            print(f"exmor run: {STOP_SIGNALS[first]}{where}", file=err)
            return 128 + first


def output_places(args: argparse.Namespace, experiment: Experiment) -> list[OutputPlace]:
    """Every file the run will write, with the option that asked for it."""
    places: list[OutputPlace] = []
    if experiment.log_path is not None and getattr(args, "log", None) is not None:
        log = OutputPlace("--log", experiment.log_path, streamed=True, kind=RUN_LOG)
        places += [log, derived(log, experiment.log_path.with_suffix(".json"), "JSON sidecar",
                                RUN_LOG_SIDECAR)]
        if experiment.level == "explore":
            places.append(derived(log, sectors_path(experiment.log_path), "sector log",
                                  SECTOR_LOG))
    out = experiment.map.out if experiment.map is not None else None
    if out is not None:
        place = OutputPlace("--map-out", out, kind=MAPS.get(out.suffix.lower()))
        places.append(place)
        if out.suffix.lower() == ".pgm":
            places.append(derived(place, out.with_suffix(".yaml"), "ROS map description",
                                  ROS_MAP_DESCRIPTION))
    if getattr(args, "bundle", None) is not None:
        places.append(OutputPlace("--bundle", args.bundle, kind=BUNDLE))
    return places


def _run(args: argparse.Namespace, out: TextIO, err: TextIO, scratch: Path,
         signals: SignalStop) -> int:
    try:
        if getattr(args, "from_bundle", None) is not None:
            experiment = read_bundle(args.from_bundle, scratch / "bundle")
            experiment = experiment.with_(log_path=args.log)
        else:
            experiment = experiment_from_args(args)
        check_places(output_places(args, experiment))
        if getattr(args, "bundle", None) is not None and experiment.log_path is None:
            experiment = experiment.with_(log_path=scratch / "run.csv")  # for the bundle
        session = build_session(experiment)
    except (ExperimentError, OptionsError, OutputPlaceError) as exc:
        print(f"exmor run: {exc}", file=err)
        return EXIT_BAD_INPUT
    mismatch = calibration_mismatch(session)
    if mismatch is not None:
        print(f"exmor run: warning: {mismatch}".replace("\n", "\n  "), file=err)
    at_start = None if experiment.level != "goal" or experiment.goal is None else \
        goal_at_start(experiment.goal, experiment.options.goal.distance_tolerance)
    if at_start is not None:
        print(f"exmor run: warning: {at_start}", file=err)
    try:
        signals.watch(session)
        result = session.run()
        map_png = map_png_bytes(session) if getattr(args, "bundle", None) else None
    finally:
        session.close()
    bundle = getattr(args, "bundle", None)
    if bundle is not None and result.ticks == 0:  # nothing to bundle
        if holds_earlier_output(bundle):
            result.extra.setdefault("kept", []).append(str(bundle))
            bundle = None
        elif str(experiment.log_path) in (result.extra.get("kept") or ()):
            bundle = None  # its log would be an earlier run's
    if args.json:
        print(json.dumps(result.to_json()), file=out)
    else:
        print(summary(result), file=out)
    kept = [path for path in result.extra.get("kept") or () if scratch not in Path(path).parents]
    if kept:
        print(f"exmor run: the run ended before its first tick; kept as they were: "
              f"{', '.join(kept)}", file=err)
    failures = list(result.extra.get("write_failures") or ())
    for failure in failures:
        print(f"exmor run: {failure}", file=err)
    if bundle is not None:
        try:
            write_bundle(args.bundle, experiment, result, map_png=map_png)
        except (OSError, ExperimentError) as exc:
            reason = write_problem(exc) if isinstance(exc, OSError) else str(exc)
            failures.append(f"--bundle {args.bundle}: the bundle was not written: {reason}")
            print(f"exmor run: {failures[-1]}; {_keep_log(experiment.log_path, scratch)}",
                  file=err)
    if failures or result.outcome is Outcome.ERROR:
        return EXIT_FAILED
    return 128 + signals.received[0] if signals.received else EXIT_DONE


def _keep_log(log: Path | None, scratch: Path) -> str:
    """When a bundle fails, the run is not lost: a log of the user's own stays where it
    is; the bundle's temporary one is copied to the window's runs folder."""
    if log is None or not log.exists():
        return "the run kept no log"
    if scratch not in log.parents:
        return f"the run log is {log}"
    from exmor.session.run_folder import default_runs_dir, new_log_path

    try:
        folder = default_runs_dir()
        folder.mkdir(parents=True, exist_ok=True)
        kept = new_log_path(folder)
        for source, target in ((log, kept), (log.with_suffix(".json"), kept.with_suffix(".json")),
                               (sectors_path(log), sectors_path(kept))):
            if source.exists():
                shutil.copyfile(source, target)
    except OSError as exc:
        return f"the run log could not be kept either: {write_problem(exc)}"
    return f"the run log is kept as {kept} (exmor replay shows it)"


class SignalStop:
    """SIGINT and SIGTERM for the whole command, from before the files are read.

    Before the session exists (reading files, opening the link) a signal is remembered
    and the run, once built, ends without a tick; while it runs, the first one ends it at
    the next tick boundary, as the window's Stop does; either way the motors get D,0,0
    and the run log says `interrupted`. A second signal interrupts at once (KeyboardInterrupt:
    a start that hangs, a controller that hangs, the wait for a silent robot's reply to
    D,0,0), except while the ended run writes its files, which is quick and must not be
    cut. `received` lists the signals; the exit status is 128 + the first."""

    def __init__(self) -> None:
        self.received: list[int] = []
        self.session: Any = None
        self._previous: dict[int, Any] = {}

    def __enter__(self) -> SignalStop:
        self._previous = {sig: signal.signal(sig, self._handle) for sig in STOP_SIGNALS}
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, old in self._previous.items():
            signal.signal(sig, old)

    def watch(self, session: Any) -> None:
        """From now on a signal stops `session`; one already received stops it at once."""
        self.session = session
        if self.received:
            session.request_stop(STOP_SIGNALS[self.received[0]], Outcome.INTERRUPTED)

    def _handle(self, signum: int, _frame: object) -> None:
        first = not self.received
        self.received.append(signum)
        session = self.session
        if first:
            if session is not None:
                session.request_stop(STOP_SIGNALS[signum], Outcome.INTERRUPTED)
            return
        if session is not None and session.writing_results:
            return
        raise KeyboardInterrupt


def summary(result: RunResult) -> str:
    """The result in a few plain lines."""
    lines = [f"{result.outcome.value}: {result.message}",
             f"time {result.sim_time:.2f} s ({result.ticks} ticks, {result.wall_time:.2f} s wall)"]
    pose = pose_json(result.pose)
    lines.append(f"odometry pose x {pose['x']} mm, y {pose['y']} mm, heading {pose['heading']}°")
    if result.true_pose is not None:
        true = pose_json(result.true_pose)
        lines.append(f"true pose     x {true['x']} mm, y {true['y']} mm, heading {true['heading']}°")
        lines.append(f"path {result.path_length:.0f} mm, {result.collisions} collision(s)")
    if result.goal_error is not None:
        heading = result.goal_error["heading"]
        lines.append(f"goal error {result.goal_error['distance']} mm"
                     + (f", {heading}°" if heading is not None else ""))
    for stall in result.extra.get("stalls") or ():
        lines.append(f"stall at {stall['start']:.1f} s: {stall['text']}")
    return "\n".join(lines)
