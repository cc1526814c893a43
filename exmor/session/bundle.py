"""An experiment bundle: one zip with everything needed to report a run and run it again.

`exmor run … --bundle OUT.zip` writes it after the run; `exmor run --from OUT.zip` reads it
back and runs the same experiment, which on the twin gives the same result (same world,
seed, options, controllers, calibration). A teacher gets one file per student instead of a
folder of loose files and a description of how they were run.

Inside: `experiment.json` (how the run was made; the files named by their place in the
zip), `summary.txt` (the result in words and how to rerun it), `result.json`, `options.toml`,
`calibration.toml` (the IR profile the run used), `world.toml` (on the twin),
`controllers/<level>.rules|.fcl` (every controller file, the shipped defaults too),
`run.csv` and `run.json` (the log; `run.sectors.jsonl` too for an exploration, so that the
unpacked log replays with its sectors) and, when the run built one, `map.png`.
"""

from __future__ import annotations

import io
import json
import math
import tempfile
import zipfile
from pathlib import Path
from typing import Any

from exmor.atomic import write_bytes_atomically
from exmor.behaviours.percept import Goal
from exmor.calibration import save_profile
from exmor.khepera.twin.world import World
from exmor.khepera.twin.world_file import parse_world
from exmor.session.experiment import Experiment, ExperimentError
from exmor.session.link import builtin_world
from exmor.session.mapping import MapSettings
from exmor.session.options import (SensorOptions, dump_options, load_options,
                                   resolve_profile)
from exmor.session.records import RunResult
from exmor.session.robot_choice import robot_json
from exmor.session.runlog import sectors_path

FORMAT = 1


def write_bundle(path: str | Path, exp: Experiment, result: RunResult, *,
                 map_png: bytes | None = None,
                 texts: dict[str, tuple[str, str]] | None = None) -> Path:
    """Write the bundle of a finished run (atomically); OSError when it cannot be written,
    ExperimentError when the run's files cannot be read or are not files (a plugin's
    controller name). `texts` gives, per level, a program that ran instead of its file
    (an edit applied in the window) and its suffix: the bundle keeps what really ran."""
    texts = texts or {}
    files: dict[str, bytes] = {}
    described: dict[str, Any] = {"format": FORMAT, "level": exp.level, "seed": exp.seed,
                                 "ideal": exp.ideal, "port": exp.port,
                                 "robot": robot_json(exp.options.robot.profile),
                                 "plugin_levels": list(exp.plugin_levels),
                                 "goal": None if exp.goal is None else
                                 [exp.goal.x, exp.goal.y, exp.goal.heading_deg],
                                 "max_time": exp.max_time,
                                 "map": exp.map.describe() if exp.map else None,
                                 "world": None, "controllers": {}}
    if exp.world is not None:
        files["world.toml"] = _read(exp.world)
        described["world"] = "world.toml"
    for level, source in exp.controller_files().items():
        if level in texts:
            text, suffix = texts[level]
            name = f"controllers/{level}{suffix.lower()}"
            files[name] = text.encode("utf-8")
            described["controllers"][level] = name
            continue
        if not source.suffix and not source.exists():
            raise ExperimentError(f"the {level} controller {source} is a plugin's name: a "
                                  "bundle can only hold controller files")
        name = f"controllers/{level}{source.suffix.lower()}"
        files[name] = _read(source)
        described["controllers"][level] = name
    try:
        world_text = files.get("world.toml", b"").decode("utf-8", "replace") or None
        profile = resolve_profile(exp.options, exp.options_path, _twin_light(exp, world_text))
    except (OSError, ValueError) as exc:
        raise ExperimentError(str(exc)) from None
    with tempfile.TemporaryDirectory() as folder:
        save_profile(Path(folder) / "calibration.toml", profile)
        files["calibration.toml"] = (Path(folder) / "calibration.toml").read_bytes()
    options = exp.options.replace(sensors=SensorOptions(profile="calibration.toml"))
    files["options.toml"] = dump_options(options).encode("utf-8")
    if exp.log_path is not None and exp.log_path.exists():
        files["run.csv"] = exp.log_path.read_bytes()
        meta = exp.log_path.with_suffix(".json")
        if meta.exists():
            files["run.json"] = meta.read_bytes()
        sectors = sectors_path(exp.log_path)
        if sectors.exists():
            files["run.sectors.jsonl"] = sectors.read_bytes()
    if map_png is not None:
        files["map.png"] = map_png
    data = result.to_json()
    files["result.json"] = (json.dumps(data, indent=2) + "\n").encode("utf-8")
    files["experiment.json"] = (json.dumps(described, indent=2) + "\n").encode("utf-8")
    files["summary.txt"] = _summary(exp, result, Path(path).name).encode("utf-8")
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(files):
            archive.writestr(name, files[name])
    target = Path(path)
    write_bytes_atomically(target, buffer.getvalue())
    return target


def read_bundle(path: str | Path, folder: Path) -> Experiment:
    """Unpack a bundle into `folder` and return its experiment (files pointing there).
    ExperimentError, naming the bundle, when it is not one."""
    source = Path(path)
    if source.exists() and not source.is_file():  # /dev/zero was read without end
        raise ExperimentError(f"{source}: not a bundle file")
    try:
        with zipfile.ZipFile(source) as archive:
            names = set(archive.namelist())
            if "experiment.json" not in names:
                raise ExperimentError(f"{source}: not an ExmoR bundle (no experiment.json)")
            for name in names:
                if name.startswith("/") or ".." in Path(name).parts:
                    raise ExperimentError(f"{source}: refusing the entry {name!r}")
            archive.extractall(folder)
    except (OSError, zipfile.BadZipFile) as exc:
        raise ExperimentError(f"{source}: cannot read the bundle: {exc}") from None
    try:
        described = json.loads((folder / "experiment.json").read_text(encoding="utf-8"))
        if not isinstance(described, dict):
            raise ExperimentError(f"{source}: a damaged bundle: its experiment.json is no "
                                  "object")
        if described.get("format") != FORMAT:
            raise ExperimentError(f"{source}: bundle format {described.get('format')!r}, "
                                  f"this ExmoR reads format {FORMAT}")
        options_path = folder / "options.toml"
        options = load_options(options_path)
        controllers = {level: _inside(source, folder, name)
                       for level, name in described.get("controllers", {}).items()}
        goal = described.get("goal")
        mapped = described.get("map")
        seed, max_time = described["seed"], described.get("max_time")
        if type(seed) is not int or seed < 0:
            raise ExperimentError(f"{source}: a damaged bundle: the seed {seed!r} is no "
                                  "whole number of at least 0")
        if max_time is not None and (type(max_time) not in (int, float)
                                     or not 0 < max_time < math.inf):
            raise ExperimentError(f"{source}: a damaged bundle: the time limit {max_time!r} "
                                  "is no positive number of seconds")
        return Experiment(
            level=described["level"], seed=seed,
            ideal=bool(described["ideal"]),
            world=_inside(source, folder, described["world"]) if described.get("world")
            else None,
            port=described.get("port") if not described.get("world") else None,
            avoid_file=controllers.get("avoid"), forward_file=controllers.get("forward"),
            goal_file=controllers.get("goal"),
            plugin_levels=tuple(described.get("plugin_levels", ())),
            goal=None if goal is None else Goal(*goal), max_time=described.get("max_time"),
            map=None if mapped is None else MapSettings(
                method=mapped["method"], storage=mapped["storage"], cell=mapped["cell"],
                sensors=tuple(mapped["sensors"])),
            options=options, options_path=options_path)
    except ExperimentError:
        raise
    except RecursionError:
        raise ExperimentError(f"{source}: a damaged bundle: its experiment.json is nested "
                              "too deep") from None
    except KeyError as exc:
        raise ExperimentError(f"{source}: a damaged bundle: its experiment.json lacks "
                              f"{exc}") from None
    except (OSError, ValueError, TypeError, AttributeError) as exc:
        raise ExperimentError(f"{source}: a damaged bundle: {exc}") from None


def _inside(source: Path, folder: Path, name: object) -> Path:
    """`folder / name` for a file the bundle names, which must be one of its own: a name
    leading out of it (`../../etc/passwd`, `/etc/hostname`) was followed and read."""
    if not isinstance(name, str):
        raise ExperimentError(f"{source}: a damaged bundle: the file name {name!r} is no text")
    path = (folder / name).resolve()
    if folder.resolve() not in path.parents:
        raise ExperimentError(f"{source}: a damaged bundle: it names {name!r}, a file "
                              "outside it")
    return path


def _twin_light(exp: Experiment, world_text: str | None = None) -> str | None:
    """The light the twin's world of `exp` is lit by, for the `auto` calibration profile:
    of `world_text` (the world file's text, read for the bundle), else of the World or the
    built-in world; None on a robot."""
    if exp.port is not None:
        return None
    if isinstance(exp.world, World):
        return exp.world.light
    if exp.world is None:
        return builtin_world(exp.level).light
    if world_text is None:
        return None
    try:
        return parse_world(world_text, source=str(exp.world)).light
    except ValueError:
        return None


def _read(path: Path) -> bytes:
    try:
        return Path(path).read_bytes()
    except OSError as exc:
        raise ExperimentError(f"{path}: cannot read: {exc.strerror or exc}") from None


def _summary(exp: Experiment, result: RunResult, bundle_name: str) -> str:
    robot = exp.options.robot.profile.title
    where = f"a {robot} at port {exp.port}" if exp.port else (
        f"the {robot} twin in world.toml" if exp.world
        else f"the {robot} twin in the built-in empty box")
    lines = [f"ExmoR experiment: level {exp.level} on {where}, seed {exp.seed}"
             + (", ideal sensors" if exp.ideal else ""),
             f"outcome: {result.outcome.value}: {result.message}",
             f"time {result.sim_time:.2f} s, {result.ticks} ticks"]
    if exp.goal is not None:
        lines.append(f"goal {exp.goal.x:g}, {exp.goal.y:g}"
                     + (f", heading {exp.goal.heading_deg:g}" if exp.goal.heading_deg is not None
                        else ""))
    for key in ("exploration", "map"):
        if key in result.extra:
            lines.append(f"{key}: see result.json")
    lines += ["", f"run it again: exmor run --from {bundle_name}"]
    return "\n".join(lines) + "\n"


def map_png_bytes(session) -> bytes | None:
    """The session's map as PNG bytes (None when it built no map)."""
    if session.map_sink is None:
        return None
    with tempfile.TemporaryDirectory() as folder:
        target = Path(folder) / "map.png"
        session.save_map(target)
        return target.read_bytes()


