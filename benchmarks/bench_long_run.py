"""One simulated hour with mapping and logging: memory, log, and throughput over the hour.

Run on demand: `python benchmarks/bench_long_run.py [MINUTES]` (default 60). Prints
figures; asserts nothing. The forward level with the wall follower drives round the
several-obstacles world on the noisy twin as fast as possible, building an Elfes map and
writing the CSV log; every ten simulated minutes it prints the ticks per wall second of that
slice, the objects the garbage collector tracks, the process's peak resident size, and the
points of the true path (bounded: exmor.path).
"""

from __future__ import annotations

import resource
import sys
import tempfile
import time
import gc
from pathlib import Path

from exmor.clock import PacedClock
from exmor.session.experiment import Experiment, build_session
from exmor.session.mapping import MapSettings

ROOT = Path(__file__).resolve().parents[1]
WORLD = ROOT / "examples" / "worlds" / "several_obstacles.toml"
FOLLOWER = ROOT / "examples" / "rules" / "wall_follow_left.rules"


def main() -> None:
    minutes = float(sys.argv[1]) if len(sys.argv) > 1 else 60.0
    slice_s = 600.0 if minutes >= 20 else 60.0
    with tempfile.TemporaryDirectory() as folder:
        log = Path(folder) / "hour.csv"
        session = build_session(Experiment(level="forward", world=WORLD, seed=5,
                                           forward_file=FOLLOWER, max_time=minutes * 60 + 5,
                                           map=MapSettings(method="elfes"), log_path=log),
                                clock=PacedClock(None))
        marks: list[tuple[float, int, float]] = []  # sim time, ticks, wall
        next_mark = slice_s
        t0 = time.perf_counter()
        print(f"{'sim min':>7s} {'ticks/s':>8s} {'objects':>8s} {'peak RSS MB':>11s} "
              f"{'path pts':>9s} {'map cells':>10s}")

        def on_tick(record) -> None:
            nonlocal next_mark
            if record.time >= next_mark:
                next_mark += slice_s
                now = time.perf_counter()
                last_t, last_ticks, last_wall = marks[-1] if marks else (0.0, 0, t0)
                rate = (session.ticks - last_ticks) / (now - last_wall)
                marks.append((record.time, session.ticks, now))
                objects = len(gc.get_objects())
                rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
                cells = session.map_sink.grid_map.probability_image().prob.size
                print(f"{record.time / 60:7.0f} {rate:8.0f} {objects:8d} {rss:11.0f} "
                      f"{len(session.true_path):9d} {cells:10d}")

        session.listeners.append(on_tick)  # (5 s past the hour: the last slice ends first)
        result = session.run()
        wall = time.perf_counter() - t0
        session.close()
        rows = sum(1 for _ in log.open()) - 1
        rates = [(b[1] - a[1]) / (b[2] - a[2]) for a, b in zip(marks, marks[1:])]
        print(f"{result.ticks} ticks in {wall:.1f} s wall ({result.sim_time / wall:.0f}x real "
              f"time), {result.message}")
        print(f"log: {rows} rows for {result.ticks} ticks ({'complete' if rows == result.ticks else 'INCOMPLETE'}), "
              f"{log.stat().st_size / 1e6:.1f} MB")
        if len(rates) >= 2:
            print(f"throughput: last slice {rates[-1]:.0f} ticks/s against second "
                  f"{rates[0]:.0f} ({rates[-1] / rates[0]:.0%})")


if __name__ == "__main__":
    main()
