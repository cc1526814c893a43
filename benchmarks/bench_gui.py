"""Window figures: map-view paint time, and the loop rate with the window open.

Run on demand: `QT_QPA_PLATFORM=offscreen python benchmarks/bench_gui.py`. Prints figures;
asserts nothing.

1. Paint time of the map view with a 400 x 400 cell map and 50,000-point paths: from
   scratch (after a zoom or pan), when a new map image arrives, and a usual frame.
2. Ticks per wall second of a run on the twin at its fastest speed, headless against with
   the window open and drawing (the issue's limit: the window may cost at most 10 %), and
   the share of the wall time the loop's thread was running: on a shared machine the tick
   rate swings by a fifth between runs, so window runs alternate with headless ones and each
   is compared with its two neighbours, and the same comparison between headless runs shows
   how much of the spread is the machine; the running share shows what the window's GIL
   takes from the loop.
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
from exmor.session.mapping import MapSettings  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
WORLD = ROOT / "examples" / "worlds" / "one_obstacle.toml"


def paint_times(app: QApplication) -> dict[str, float]:
    """Processor seconds of the map view's paints, with a 400 x 400 cell map and paths of
    50,000 points each: from scratch (after a zoom), when a new map image arrives, and a
    usual frame (the robot moved, 100 new path points)."""
    from dataclasses import replace

    from exmor.behaviours.percept import Pose
    from exmor.gui.host import SessionHost
    from exmor.gui.main_window import MainWindow

    host = SessionHost(Path("/tmp/exmor-bench-options.toml"))
    window = MainWindow(host)
    window.resize(1500, 920)
    window.show()
    window.timer.stop()  # the benchmark hands the view its snapshots itself
    host.connect_twin(WORLD)
    host.start()
    deadline = time.monotonic() + 30
    while host.snapshot() is None or host.snapshot().record is None:
        app.processEvents()
        if time.monotonic() > deadline:
            raise RuntimeError("the run did not start")
    host.pause()
    snap = host.snapshot()
    t = np.linspace(0, 40 * math.pi, 50_100)
    path = list(zip(250 + 200 * np.cos(t) * (1 + t / 400), 200 * np.sin(t)))
    rng = np.random.default_rng(0)

    def grid() -> MapImage:
        return MapImage(np.clip(rng.random((400, 400)), 0, 1), -500.0, -500.0, 2.5)

    view = window.map_view
    figures: dict[str, list[float]] = {"from scratch": [], "new map image": [], "frame": []}
    version = snap.version
    for _ in range(9):
        version += 1
        big = replace(snap, odometry_path=path[:50_000], true_path=path[:50_000],
                      version=version, map_image=grid())
        view.set_snapshot(big)
        view.paths.invalidate()
        t0 = time.thread_time()
        view.repaint()
        figures["from scratch"].append(time.thread_time() - t0)
        version += 1
        view.set_snapshot(replace(big, version=version, map_image=grid()))
        t0 = time.thread_time()
        view.repaint()
        figures["new map image"].append(time.thread_time() - t0)
        for k in range(1, 11):
            version += 1
            end = 50_000 + 10 * k
            x, y = path[end - 1]
            record = replace(snap.record, pose=Pose(x, y, 0.1 * k), true_pose=Pose(x, y, 0.1 * k))
            moved = replace(big, version=version, record=record, odometry_path=path[:end],
                            true_path=path[:end], map_image=big.map_image)
            t0 = time.thread_time()
            view.set_snapshot(moved)
            app.processEvents()  # the partial repaint the snapshot asked for
            figures["frame"].append(time.thread_time() - t0)
    window.close()
    return {name: statistics.median(values) for name, values in figures.items()}


class LoopClock:
    """A session listener (it runs on the loop's thread) that notes, from the first tick
    to the last, the wall time and the processor time the loop's thread got. Their ratio
    says how much of the time the loop could run: what the window takes from it shows
    there even when other programs on a shared machine slow both runs alike."""

    def __init__(self) -> None:
        self.first: tuple[float, float] | None = None
        self.last: tuple[float, float] | None = None
        self.ticks = 0

    def __call__(self, record) -> None:
        now = (time.perf_counter(), time.thread_time())
        if self.first is None:
            self.first = now
        self.last = now
        self.ticks += 1

    def rate(self) -> float:
        return (self.ticks - 1) / (self.last[0] - self.first[0])

    def running_share(self) -> float:
        return (self.last[1] - self.first[1]) / (self.last[0] - self.first[0])


def loop_rate(app: QApplication | None, seconds: float = 300.0,
              mapping: bool = False) -> LoopClock:
    """A run of `seconds` simulated time at the fastest speed, headless (`app` None) or
    with the window open, with or without a grid map being built."""
    map_settings = MapSettings(method="elfes") if mapping else None
    clock = LoopClock()
    if app is None:
        session = build_session(Experiment(level="forward", world=WORLD, max_time=seconds,
                                           map=map_settings),
                                clock=PacedClock(None))
        session.listeners.append(clock)
        session.run()
        session.close()
        return clock
    from PySide6.QtCore import QEventLoop, QTimer

    from exmor.gui.host import SessionHost
    from exmor.gui.main_window import MainWindow

    host = SessionHost(Path("/tmp/exmor-bench-options.toml"))
    window = MainWindow(host)
    window.resize(1500, 920)
    window.show()
    host.set_rate(None)
    host.connect_twin(WORLD)
    host.set_mapping(map_settings.method if map_settings else None)
    host.set_max_time(seconds)
    host.reset()
    host.session.listeners.append(clock)
    settle = QEventLoop()  # as a user would: the window is up and drawn before Start
    QTimer.singleShot(500, settle.quit)
    settle.exec()
    # Wait in Qt's own event loop, as the program does: a polling loop here would wake
    # the GUI thread a thousand times a second and cost the control loop the GIL.
    waiting = QEventLoop()
    check = QTimer()
    check.timeout.connect(lambda: host.session.result is not None and waiting.quit())
    check.start(100)
    host.start()
    waiting.exec()
    check.stop()
    window.close()
    return clock


def main() -> None:
    app = QApplication.instance() or QApplication([])
    print("map view paint (processor time, median), 400 x 400 cells, 50,000-point paths:")
    for name, seconds in paint_times(app).items():
        print(f"  {name:14s} {seconds * 1e3:6.2f} ms")
    pairs = 11
    print(f"loop at the twin's fastest speed, 300 s simulated, {pairs} pairs of runs (headless,")
    print("window, headless): each window run against the mean of the headless runs beside")
    print("it, so that the shared machine's slow and fast spells fall on both sides; the")
    print("'noise' line compares each headless run with the next one the same way;")
    print("'running' = share of the wall time the loop's thread was on a processor")
    for mapping in (False, True):
        headless = [loop_rate(None, mapping=mapping)]
        window: list[LoopClock] = []
        for _ in range(pairs):
            window.append(loop_rate(app, mapping=mapping))
            headless.append(loop_rate(None, mapping=mapping))
        h = [c.rate() for c in headless]
        ratios = [w.rate() * 2 / (h[i] + h[i + 1]) for i, w in enumerate(window)]
        noise = [h[i + 1] * 2 / (h[i] + h[i + 2]) for i in range(len(h) - 2)]
        share = {k: statistics.median(c.running_share() for c in v)
                 for k, v in (("headless", headless), ("window", window))}
        what = "forward + Elfes map" if mapping else "forward, no map"
        quartiles = statistics.quantiles(ratios, n=4)
        print(f"  {what}: headless median {statistics.median(h):5.0f} ticks/s, with window "
              f"{statistics.median(w.rate() for w in window):5.0f}")
        print(f"    window/headless: median {statistics.median(ratios):.1%} (quartiles "
              f"{quartiles[0]:.0%}-{quartiles[2]:.0%}), running {share['window']:.1%} vs "
              f"{share['headless']:.1%} (limit 90 %)")
        print(f"    noise, headless/headless: median {statistics.median(noise):.1%}, quartiles "
              f"{statistics.quantiles(noise, n=4)[0]:.0%}-{statistics.quantiles(noise, n=4)[2]:.0%}")

if __name__ == "__main__":
    main()
