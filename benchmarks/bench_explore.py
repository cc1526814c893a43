"""Exploration figures: per shipped world, simulated time to explore it, wall time, ratio.

Run on demand: `python benchmarks/bench_explore.py`. Prints figures; asserts nothing.
With ideal sensors and odometry (one run per world) and with the twin's default noise
(seeds 1 to 3): whether the exploration completed, its simulated and wall time and their
ratio, the coverage of the reachable free area, the obstacles found, and the revisits
(obstacles or walls circled again, the paper's known weakness).

`--world one_obstacle --repeats 5` times one world instead: the best and median wall time
of that many explorations with ideal sensors and with noise (seed 1), each the same run
(issue 17's target for one_obstacle: at most 0.2 s).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from exmor.khepera.twin.world import World
from exmor.session.experiment import Experiment, build_session
from exmor.session.options import Options, RobotOptions

WORLDS = Path(__file__).resolve().parents[1] / "examples" / "worlds"


def explore(world: Path | World, *, ideal: bool, seed: int, robot: str = "khepera1",
            time_limit: float | None = None) -> tuple[dict, float]:
    """One exploration of `world` (a file or a World) by the `robot` model's twin (giving
    up after the options' explore.time_limit, or `time_limit` s): its report and the wall
    time."""
    options = Options(robot=RobotOptions(model=robot))
    if time_limit is not None:
        options = options.replace(explore=options.explore.replace(time_limit=time_limit))
    session = build_session(Experiment(level="explore", world=world, ideal=ideal, seed=seed,
                                       max_time=None, options=options))
    t0 = time.perf_counter()
    try:
        result = session.run()
    finally:
        session.close()
    return result.extra["exploration"], time.perf_counter() - t0


def row(name: str, report: dict, wall: float) -> str:
    found = report["obstacles"]
    sim = report["time"] or 0.0
    return (f"{name:24s} {'yes' if report['complete'] else 'NO ':4s} {sim:7.1f} s "
            f"{wall:6.2f} s {sim / wall:6.0f}x  {report['coverage']:5.3f}  "
            f"{found['found']}/{found['total']}  {report['revisits']:3d}")


def repeated(name: str, repeats: int) -> None:
    """Best and median wall time of `repeats` explorations of one shipped world per mode."""
    world = WORLDS / f"{name}.toml"
    print(f"{name}: wall time of {repeats} explorations (the same run each time)")
    for ideal in (True, False):
        runs = [explore(world, ideal=ideal, seed=1) for _ in range(repeats)]
        walls = [wall for _, wall in runs]
        report = runs[0][0]
        print(f"  {'ideal' if ideal else 'noise 1':8s} sim {report['time'] or 0:6.1f} s  "
              f"wall best {min(walls):5.2f} s  median {statistics.median(walls):5.2f} s  "
              f"({(report['time'] or 0) / min(walls):.0f}x at best), complete "
              f"{'yes' if report['complete'] else 'NO'}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", help="time this shipped world only (its file's stem)")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    if args.world:
        repeated(args.world, args.repeats)
        return
    print(f"{'world (mode)':24s} {'done':4s} {'sim':>9s} {'wall':>8s} {'ratio':>7s}  "
          f"{'cover':5s}  obst  revisits", flush=True)
    for world in sorted(WORLDS.glob("*.toml")):
        report, wall = explore(world, ideal=True, seed=1)
        print(row(f"{world.stem} (ideal)", report, wall), flush=True)
        noisy = [explore(world, ideal=False, seed=seed) for seed in (1, 2, 3)]
        for seed, (report, wall) in zip((1, 2, 3), noisy):
            print(row(f"{world.stem} (noise {seed})", report, wall), flush=True)
        done = sum(r["complete"] for r, _ in noisy)
        print(f"{'':24s} noise: {done}/3 complete, median sim time "
              f"{statistics.median(r['time'] or 0 for r, _ in noisy):.0f} s, median coverage "
              f"{statistics.median(r['coverage'] for r, _ in noisy):.3f}", flush=True)


if __name__ == "__main__":
    main()
