"""Window figures: map-view paint time, and the loop rate with the window open.

Run on demand: `QT_QPA_PLATFORM=offscreen python benchmarks/bench_gui.py`. Prints figures;
asserts nothing.

1. Paint time of the map view with a 400 x 400 cell map and a 50,000-point path (median
   of repeated full repaints, offscreen).
2. Ticks per wall second of a run on the twin at its fastest speed, headless against with
   the window open and drawing (the issue's limit: the window may cost at most 10 %).
"""

from __future__ import annotations

import math
import os
import statistics
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import numpy as np  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from exmor.clock import PacedClock  # noqa: E402
from exmor.maps.base import MapImage  # noqa: E402
from exmor.session.experiment import Experiment, build_session  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
WORLD = ROOT / "examples" / "worlds" / "one_obstacle.toml"


def paint_time(app: QApplication) -> float:
    from dataclasses import replace

    from exmor.gui.host import SessionHost
    from exmor.gui.main_window import MainWindow

    host = SessionHost(Path("/tmp/exmor-bench-options.toml"))
    window = MainWindow(host)
    window.resize(1500, 920)
    window.show()
    host.connect_twin(WORLD)
    host.start()
    deadline = time.monotonic() + 30
    while host.snapshot() is None or host.snapshot().record is None:
        app.processEvents()
        if time.monotonic() > deadline:
            raise RuntimeError("the run did not start")
    host.pause()
    snap = host.snapshot()
    t = np.linspace(0, 40 * math.pi, 50_000)
    path = list(zip(250 + 200 * np.cos(t) * (1 + t / 400), 200 * np.sin(t)))
    prob = np.clip(np.random.default_rng(0).random((400, 400)), 0, 1)
    big = replace(snap, odometry_path=path, true_path=path, version=snap.version + 1,
                  map_image=MapImage(prob, -500.0, -500.0, 2.5))
    view = window.map_view
    view.set_snapshot(big)
    times = []
    for _ in range(15):
        view.set_snapshot(replace(big, version=big.version + len(times) + 1))
        t0 = time.perf_counter()
        view.repaint()
        times.append(time.perf_counter() - t0)
    window.close()
    return statistics.median(times)


def loop_rate(app: QApplication | None, seconds: float = 40.0) -> float:
    """Ticks per wall second over `seconds` of simulated time at the fastest speed."""
    if app is None:
        session = build_session(Experiment(level="forward", world=WORLD, max_time=seconds),
                                clock=PacedClock(None))
        t0 = time.perf_counter()
        result = session.run()
        wall = time.perf_counter() - t0
        session.close()
        return result.ticks / wall
    from exmor.gui.host import SessionHost
    from exmor.gui.main_window import MainWindow

    host = SessionHost(Path("/tmp/exmor-bench-options.toml"))
    window = MainWindow(host)
    window.resize(1500, 920)
    window.show()
    host.set_rate(None)
    host.connect_twin(WORLD)
    host.set_max_time(seconds)
    host.reset()
    t0 = time.perf_counter()
    host.start()
    while host.session.result is None:
        app.processEvents()
        time.sleep(0.001)
    wall = time.perf_counter() - t0
    ticks = host.session.ticks
    window.close()
    return ticks / wall


def main() -> None:
    app = QApplication.instance() or QApplication([])
    paint = paint_time(app)
    print(f"map view repaint, 400 x 400 cells + 50,000-point paths: {paint * 1e3:.1f} ms")
    headless = loop_rate(None)
    windowed = loop_rate(app)
    print(f"loop at the twin's fastest speed: headless {headless:.0f} ticks/s, "
          f"with the window {windowed:.0f} ticks/s ({windowed / headless:.0%} of headless; "
          "limit 90 %)")


if __name__ == "__main__":
    main()
