"""Grid-map figures: µs per tick update, and whether a large map updates as fast as a small one.

Run on demand: `python benchmarks/bench_maps.py [--ticks N]`. Prints figures and asserts
nothing (shared, noisy machines: compare runs on one machine). Target (issue 17): one
tick (8 readings) at 5 mm cells in at most 50 µs, for every method, counting the views a
map keeps until it is read (each timing ends with `flush()`).

1. µs per tick for each method, dynamic and static storage, the robot driving a loop
   with a mix of hits and nothing-seen readings (as in an arena).
2. The same ticks on a dynamic map already grown to 10 m x 10 m against one of 0.5 m x
   0.5 m: the ratio must be near 1 (the cost of one update does not depend on the map's
   size).
3. ms to draw the whole map (`probability_image`) of each size, for comparison: that cost
   does grow with the map, and is paid only when a map is drawn, scored or saved.
"""

from __future__ import annotations

import argparse
import math
import time

from exmor.body import KHEPERA_I
from exmor.maps import METHODS, Reading, make_map

DISTANCES = (22.0, 41.0, math.inf, math.inf, 35.0, 18.0, math.inf, 55.0)


def ticks(count: int) -> list[list[Reading]]:
    """A robot driving a 200 mm circle, all eight sensors per tick."""
    views = []
    for k in range(count):
        angle = k * 0.01
        x, y, heading = 100.0 * math.cos(angle), 100.0 * math.sin(angle), angle + math.pi / 2
        c, s = math.cos(heading), math.sin(heading)
        views.append([
            Reading(x + m.x * c - m.y * s, y + m.x * s + m.y * c, heading + m.direction,
                    DISTANCES[(i + k // 50) % 8])
            for i, m in enumerate(KHEPERA_I.sensors)])
    return views


def us_per_tick(grid, views, repeat: int = 3) -> float:
    """Best of `repeat` passes over the views, µs per update."""
    best = math.inf
    for _ in range(repeat):
        start = time.perf_counter()
        for view in views:
            grid.update(view)
        grid.flush()  # the views a map keeps until it is read are part of the cost
        best = min(best, time.perf_counter() - start)
    return best / len(views) * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=2000, help="updates per timing")
    args = parser.parse_args()
    views = ticks(args.ticks)

    print("1. µs per tick (8 readings, 5 mm cells)")
    print(f"   {'method':18} {'dynamic':>9} {'static':>9}")
    for method in METHODS:
        dynamic = us_per_tick(make_map(method), views)
        static = us_per_tick(make_map(method, storage="static",
                                      extent=(-250.0, -250.0, 250.0, 250.0)), views)
        print(f"   {method:18} {dynamic:9.1f} {static:9.1f}")

    print("2. dynamic map of 10 m x 10 m against 0.5 m x 0.5 m, same ticks")
    print(f"   {'method':18} {'0.5 m':>9} {'10 m':>9} {'ratio':>7} {'draw 0.5 m':>11} "
          f"{'draw 10 m':>10}")
    for method in METHODS:
        small, large = make_map(method), make_map(method)
        small.store.reserve(-50, -50, 50, 50)  # 100 x 100 cells of 5 mm: 0.5 m
        large.store.reserve(-1000, -1000, 1000, 1000)  # 2000 x 2000 cells: 10 m
        t_small, t_large = us_per_tick(small, views), us_per_tick(large, views)
        draws = []
        for grid in (small, large):
            start = time.perf_counter()
            grid.probability_image()
            draws.append((time.perf_counter() - start) * 1e3)
        print(f"   {method:18} {t_small:9.1f} {t_large:9.1f} {t_large / t_small:7.2f} "
              f"{draws[0]:9.1f}ms {draws[1]:8.1f}ms")


if __name__ == "__main__":
    main()
