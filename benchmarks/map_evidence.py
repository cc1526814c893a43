"""Map quality on the twin: each method with ideal and noisy sensors, and the light lesson.

Run on demand: `python benchmarks/map_evidence.py [--images docs/images]`. Prints the
scores of a 90 s run round the one-obstacle world (the default avoid rules follow its
walls) for every method, with ideal sensors and odometry and with the twin's noise; then
the paper's lesson, in a bright world mapped with the right profile (daylight) and with
the wrong one (darkness), and writes those two maps as PNG pictures.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from exmor.maps import METHODS
from exmor.maps.export import save_map
from exmor.session.experiment import Experiment, build_session
from exmor.session.mapping import MapSettings
from exmor.session.options import Options

ROOT = Path(__file__).resolve().parents[1]
WORLD = ROOT / "examples" / "worlds" / "one_obstacle.toml"


def run(method: str, *, ideal: bool, world: Path = WORLD, profile: str = "darkness",
        seed: int = 0, out: Path | None = None) -> dict:
    options = Options()
    options = options.replace(sensors=options.sensors.replace(profile=profile))
    session = build_session(Experiment(level="forward", world=world, ideal=ideal, seed=seed,
                                       max_time=90, options=options,
                                       map=MapSettings(method=method)))
    result = session.run()
    if out is not None:
        save_map(out, session.map_sink.grid_map, session.map_sink.path_xy)
    session.close()
    return result.extra["map"]["scores"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--images", type=Path, help="folder for the lesson's two PNG maps")
    args = parser.parse_args()
    print("one-obstacle world, 90 s, sensors 0-5, 5 mm cells")
    print(f"{'method':<18} {'noise':<6} {'F1':>6} {'F1 tol':>7} {'coverage':>9} {'map score':>10}")
    for method in METHODS:
        for ideal in (True, False):
            s = run(method, ideal=ideal)
            print(f"{method:<18} {'off' if ideal else 'on':<6} {s['f1']:>6.3f} {s['f1_tol']:>7.3f} "
                  f"{s['coverage']:>9.3f} {s['map_score']:>10.1f}")
    print()
    with tempfile.TemporaryDirectory() as tmp:
        bright = Path(tmp) / "one_obstacle_daylight.toml"
        bright.write_text(WORLD.read_text().replace('light = "darkness"', 'light = "daylight"'))
        print("the lesson: the same bright world, Elfes, ideal odometry")
        for profile in ("daylight", "darkness"):
            out = args.images / f"lesson_{profile}_profile.png" if args.images else None
            s = run("elfes", ideal=True, world=bright, profile=profile, out=out)
            label = "right" if profile == "daylight" else "wrong"
            print(f"  {profile:<9} profile ({label}): F1 {s['f1']:.3f}, F1 tol {s['f1_tol']:.3f},"
                  f" map score {s['map_score']:.1f}" + (f"  -> {out}" if out else ""))


if __name__ == "__main__":
    main()
