"""`exmor calibrate`: measure a calibration profile, on the twin or on a real robot.

On the twin the program puts the robot in front of a white wall itself; on a real robot
it guides the user step by step, sensor by sensor and distance by distance, and reads the
sensors through the same driver either way.
"""

from __future__ import annotations

import argparse
import sys
from typing import TextIO

from exmor.commands import SUMMARIES
from exmor.coordinate_options import whole_number
from exmor.calibration.guide import CalibrationAborted, GuidedPositioner
from exmor.calibration.measure import calibrate, check_distances
from exmor.calibration.profile import BUILTIN_LIGHTS
from exmor.calibration.profile_file import save_profile
from exmor.calibration.twin import FAR_AWAY, distances_for, twin_driver, twin_placer
from exmor.file_options import file_name, output_file
from exmor.khepera import ports
from exmor.khepera.driver import Khepera
from exmor.khepera.errors import KheperaError
from exmor.khepera.profiles import DEFAULT_ROBOT, robot_profile
from exmor.khepera.twin.world_file import WorldError, load_world
from exmor.file_kinds import CALIBRATION_PROFILE
from exmor.output_places import OutputPlace, OutputPlaceError, check_places
from exmor.session.robot_choice import add_robot_option, twin_url
from exmor.session.runlog import write_problem

EXIT_DONE, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "calibrate", help=SUMMARIES["calibrate"],
        description="Measure how each IR sensor's raw value depends on the distance to a "
                    "white wall, sensor by sensor, at a series of known distances. On the "
                    "twin the program places the robot; on a real robot it tells you where "
                    "to put it, step by step.")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--world", type=file_name, help="on the twin, with the light of this world")
    where.add_argument("--port", help="a real robot's serial device (or a ksim:// URL)")
    add_robot_option(p, "measured, on the twin or on the port")
    p.add_argument("--out", type=output_file, required=True, help="the profile to write (TOML)")
    p.add_argument("--light", choices=BUILTIN_LIGHTS,
                   help="light condition (default: the world's, else darkness)")
    p.add_argument("--distances",
                   help="mm, increasing, comma-separated (default 5..70 in steps of 5, from "
                        "the first the robot's body allows: 10 on a Khepera II)")
    p.add_argument("--samples", type=int, default=20, help="readings averaged per point")
    p.add_argument("--seed", type=whole_number(0, "a seed"), default=0,
                   help="the twin's noise seed")
    p.add_argument("--ideal", action="store_true", help="switch the twin's noise off")
    p.add_argument("--baud", type=whole_number(1, "a baud rate"), default=None,
                   help="a real robot's baud rate (default: the robot's usual one, 9600 on a "
                        "Khepera)")
    p.set_defaults(func=calibrate_command)


def _millimetres(word: str) -> float:
    """One of --distances' numbers; ValueError naming the word that is none."""
    try:
        return float(word)
    except ValueError:
        raise ValueError(f"{word.strip()!r} is not a number (give distances in mm, "
                         "comma-separated, like 10,20,30)") from None


def calibrate_command(args: argparse.Namespace, out: TextIO | None = None,
                      err: TextIO | None = None, answers: TextIO | None = None) -> int:
    out, err, answers = out or sys.stdout, err or sys.stderr, answers or sys.stdin
    robot_model = robot_profile(getattr(args, "robot", None) or DEFAULT_ROBOT)
    try:
        distances = (distances_for(robot_model) if args.distances is None else
                     check_distances([_millimetres(d) for d in args.distances.split(",")]))
    except ValueError as exc:
        print(f"exmor calibrate: --distances: {exc}", file=err)
        return EXIT_BAD_INPUT
    if args.samples < 1:
        print("exmor calibrate: --samples must be at least 1", file=err)
        return EXIT_BAD_INPUT
    try:  # found before the measurement, not after it
        check_places([OutputPlace("--out", args.out, kind=CALIBRATION_PROFILE)])
    except OutputPlaceError as exc:
        print(f"exmor calibrate: {exc}", file=err)
        return EXIT_BAD_INPUT
    light = args.light
    try:
        if args.port is None:
            if light is None:
                light = load_world(args.world).light if args.world else "darkness"
            driver, robot = twin_driver(light, seed=args.seed, noise=not args.ideal,
                                        robot=robot_model)
            place = twin_placer(robot, robot_model.body)
            clear = (lambda: robot.place(*FAR_AWAY))
            how = f"on the {robot_model.title} twin"
            try:  # every point tried before the measurement: a bad one is bad input
                for sensor in range(len(robot_model.body.sensors)):
                    for distance in distances:
                        place(sensor, distance)
                clear()
            except ValueError as exc:
                driver.close()
                print(f"exmor calibrate: --distances: {exc}", file=err)
                return EXIT_BAD_INPUT
        else:
            light = light or "darkness"
            port = ports.open_port(twin_url(args.port, robot_model),
                                   baud=args.baud or robot_model.default_baud, timeout=1.0)
            driver = Khepera(port, timeout=1.0, profile=robot_model)
            guide = GuidedPositioner(out, answers, robot_model.body.sensor_names)
            place, clear = guide.place, guide.clear
            how = f"on {args.port} (a {robot_model.title})"
    except (WorldError, KheperaError, OSError, ValueError) as exc:
        print(f"exmor calibrate: {exc}", file=err)
        return EXIT_BAD_INPUT
    with driver:
        try:
            profile = calibrate(driver, place, clear, light=light, distances=distances,
                                samples=args.samples, how=how, robot=robot_model.name,
                                max_raw=robot_model.proximity_max)
        except CalibrationAborted as exc:
            print(f"\nexmor calibrate: {exc}", file=err)
            return EXIT_FAILED
        except (KheperaError, ValueError) as exc:
            print(f"exmor calibrate: {exc}", file=err)
            return EXIT_FAILED
    try:
        save_profile(args.out, profile)
    except OSError as exc:
        print(f"exmor calibrate: --out {args.out}: the profile was not written: "
              f"{write_problem(exc)}", file=err)
        return EXIT_FAILED
    print(f"wrote {args.out}: {len(distances)} distances x 8 sensors, {light}, "
          f"detection threshold {profile.detection_threshold}", file=out)
    return EXIT_DONE
