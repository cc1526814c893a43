"""What the largest accepted inputs cost: the world at every cap, and big polygons.

Run on demand: `python benchmarks/bench_bounds.py`. Prints figures; asserts nothing.

1. The largest world the reader accepts (10 m x 10 m, 5,000 obstacles, 50,000 corners):
   file size, load time, peak memory of the load (tracemalloc) and of the process, and
   the cost of a control tick on the twin (a forward run with a wall follower, and a
   twin step plus an N reading on their own).
2. The self-crossing check of a polygon: 1,000 and 100,000 points of a wavy circle (the
   world reader takes at most 5,000; the check itself has no cap), and the worst case the
   pruning allows at the cap: a star whose spikes all meet near its centre.
"""

from __future__ import annotations

import math
import resource
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from exmor.geometry import polygon_is_simple  # noqa: E402
from exmor.khepera.twin.robot import SimRobot  # noqa: E402
from exmor.khepera.twin.world import MAX_POLYGON_POINTS  # noqa: E402
from exmor.khepera.twin.world_file import load_world  # noqa: E402
from exmor.session.experiment import Experiment, build_session  # noqa: E402
from tests.khepera.twin.big_worlds import largest_world, round_points  # noqa: E402


def largest(folder: Path) -> None:
    path = folder / "largest.toml"
    path.write_text(largest_world())
    t0 = time.perf_counter()
    world = load_world(path)
    _ = world.geometry
    load = time.perf_counter() - t0
    tracemalloc.start()  # again, traced (tracing slows it down several times)
    _ = load_world(path).geometry
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    robot = SimRobot(world, seed=0)
    robot.set_speed(10, 10)
    t0 = time.perf_counter()
    steps = 2000
    for _ in range(steps):
        robot.advance_to(robot.time + 0.03)
        robot.proximity()
    step = (time.perf_counter() - t0) / steps
    session = build_session(Experiment(level="forward", world=path, seed=0, max_time=30,
                                       forward_file=ROOT / "examples/rules/wall_follow_left.rules"))
    t0 = time.perf_counter()
    result = session.run()
    wall = time.perf_counter() - t0
    session.close()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"largest accepted world: {len(world.obstacles)} obstacles, "
          f"{path.stat().st_size / 1e6:.1f} MB of TOML")
    print(f"  load (read, check, geometry)  {load:6.2f} s, peak {peak / 2**20:.0f} MiB traced")
    print(f"  twin step + N reading         {step * 1e6:6.0f} µs")
    print(f"  forward run, 30 s simulated   {wall / result.ticks * 1e6:6.0f} µs CPU a tick "
          f"({result.ticks} ticks)")
    print(f"  process peak RSS              {rss:6.0f} MB")


def star(count: int) -> list[tuple[float, float]]:
    return [(r * math.cos(t), r * math.sin(t)) for k in range(count)
            for t, r in [(2 * math.pi * k / count, 1000.0 if k % 2 == 0 else 10.0)]]


def polygons() -> None:
    print("self-crossing check")
    for label, points in [("1,000 points, wavy circle", round_points(1000, 0, 0, 400)),
                          ("100,000 points, wavy circle", round_points(100_000, 0, 0, 400)),
                          (f"{MAX_POLYGON_POINTS:,} points, star (worst case)",
                           star(MAX_POLYGON_POINTS))]:
        t0 = time.perf_counter()
        simple = polygon_is_simple(points)
        print(f"  {label:32s} {time.perf_counter() - t0:7.3f} s  simple: {simple}")


def main() -> None:
    with tempfile.TemporaryDirectory() as folder:
        largest(Path(folder))
    polygons()


if __name__ == "__main__":
    main()
