"""Exploration on generated rooms: the share that completes with coverage >= 0.9.

Run on demand: `python benchmarks/bench_rooms.py [--first N] [--count K] [--workers W]
[--mode ideal|noisy|both] [--robot khepera1|khepera2|epuck] [--width LOW HIGH] [--height
LOW HIGH] [--obstacles LOW HIGH] [--time-limit S]` (the last four: rooms of another size
than the generator's default, 500-1000 x 400-800 mm with 0-4 obstacles, such as a class's
own arena, and how long an exploration may take). Each seed's room
(`exmor.khepera.twin.rooms.generate_room`) is explored by the robot's twin (a Khepera I
unless `--robot` says otherwise) with ideal sensors and/or the twin's default noise (noise
seed = room seed).
Prints, per mode, the share of rooms explored completely with coverage of at least 0.9,
the median and largest simulated times, and every failure's seed, coverage, time and
reason; asserts nothing. The issue's targets: ideal >= 98 %, noisy >= 95 %.
"""

from __future__ import annotations

import argparse
import multiprocessing
import statistics
import time

from bench_explore import explore  # benchmarks/ is the script's folder

from exmor.khepera.profiles import PROFILES
from exmor.khepera.twin.rooms import RoomSpec, generate_room

GOOD_COVERAGE = 0.9


def explore_room(job: tuple) -> dict:
    """One exploration of room `seed`: (seed, ideal[, robot model[, RoomSpec[, time
    limit]]]), by a Khepera I in a room of the generator's default spec unless said
    otherwise; what the benchmark prints of it."""
    seed, ideal, *rest = job
    robot = rest[0] if rest else "khepera1"
    spec = rest[1] if len(rest) > 1 else RoomSpec()
    room = generate_room(seed, spec)
    report, wall = explore(room, ideal=ideal, seed=seed, robot=robot,
                           time_limit=rest[2] if len(rest) > 2 else None)
    return {"seed": seed, "ideal": ideal, "complete": report["complete"],
            "coverage": report["coverage"] or 0.0, "time": report["time"] or 0.0,
            "reason": report["reason"], "wall": wall,
            "obstacles": len(room.obstacles), "recoveries": report.get("recoveries", [])}


def good(run: dict) -> bool:
    return run["complete"] and run["coverage"] >= GOOD_COVERAGE


def summary(mode: str, runs: list[dict]) -> list[str]:
    ok = [r for r in runs if good(r)]
    times = [r["time"] for r in runs]
    lines = [f"{mode}: {len(ok)}/{len(runs)} = {100 * len(ok) / len(runs):.1f} % complete "
             f"with coverage >= {GOOD_COVERAGE}; sim time median {statistics.median(times):.0f} s, "
             f"max {max(times):.0f} s; median coverage "
             f"{statistics.median(r['coverage'] for r in runs):.3f}"]
    recovered = {}
    for r in runs:
        for event in r["recoveries"]:
            recovered[event["phase"]] = recovered.get(event["phase"], 0) + 1
    if recovered:
        lines.append("  recoveries: " + ", ".join(f"{k} {v}" for k, v in sorted(recovered.items())))
    for r in runs:
        if not good(r):
            lines.append(f"  seed {r['seed']:5d} ({r['obstacles']} obstacles): "
                         f"{'complete' if r['complete'] else 'INCOMPLETE'}, coverage "
                         f"{r['coverage']:.3f}, {r['time']:.0f} s: {r['reason']}")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--first", type=int, default=0, help="first room seed (default 0)")
    parser.add_argument("--count", type=int, default=100, help="rooms (default 100)")
    parser.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    parser.add_argument("--mode", choices=("ideal", "noisy", "both"), default="both")
    parser.add_argument("--robot", choices=sorted(PROFILES), default="khepera1",
                        help="the twin's robot model (default khepera1)")
    default = RoomSpec()
    for name in ("width", "height", "obstacles"):
        low, high = getattr(default, name)
        parser.add_argument(f"--{name}", type=type(low), nargs=2, metavar=("LOW", "HIGH"),
                            default=(low, high), help=f"the rooms' {name} range (default "
                            f"{low:g} {high:g}{'' if name == 'obstacles' else ' mm'})")
    parser.add_argument("--time-limit", type=float, default=None,
                        help="s before an exploration gives up (default: the options' "
                             "explore.time_limit, 1200)")
    args = parser.parse_args()
    try:
        spec = RoomSpec(width=tuple(args.width), height=tuple(args.height),
                        obstacles=tuple(args.obstacles))
    except ValueError as exc:
        parser.error(str(exc))
    seeds = range(args.first, args.first + args.count)
    modes = [m for m in ("ideal", "noisy") if args.mode in (m, "both")]
    jobs = [(seed, mode == "ideal", args.robot, spec, args.time_limit)
            for mode in modes for seed in seeds]
    t0 = time.perf_counter()
    with multiprocessing.Pool(args.workers) as pool:
        runs = pool.map(explore_room, jobs, chunksize=1)
    shape = "" if spec == default else (
        f", {spec.width[0]:g}-{spec.width[1]:g} x {spec.height[0]:g}-{spec.height[1]:g} mm, "
        f"{spec.obstacles[0]}-{spec.obstacles[1]} obstacles")
    limit = "" if args.time_limit is None else f", time limit {args.time_limit:g} s"
    print(f"rooms {args.first}..{args.first + args.count - 1} ({args.robot}{shape}{limit}), "
          f"{time.perf_counter() - t0:.0f} s wall on {args.workers} workers")
    for mode in modes:
        print("\n".join(summary(mode, [r for r in runs if r["ideal"] == (mode == "ideal")])))


if __name__ == "__main__":
    main()
