"""The same experiments on every robot model's twin: do they complete as on the Khepera I?

Run on demand: `python benchmarks/bench_robots.py [--models epuck,khepera2] [--seeds 1,2,3]`.
Prints figures; asserts nothing. Per robot model (exmor/khepera/profiles.py): the shipped
worlds explored with ideal sensors (seed 1) and with the twin's noise (each seed):
complete, simulated time, coverage, obstacles found, contacts (times the body came against
something, counted on the twin's 10 ms ticks) and seconds in contact; then six goals in the open arena
(noise on): reached, simulated time, final distance from the goal.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from exmor.behaviours.percept import Goal
from exmor.khepera.profiles import PROFILES
from exmor.session.experiment import Experiment, build_session
from exmor.session.options import Options, RobotOptions

WORLDS = Path(__file__).resolve().parents[1] / "examples" / "worlds"
GOALS = (Goal(300, 200, 0), Goal(-250, 300, 90), Goal(400, -100, -45), Goal(0, -350, 180),
         Goal(-300, -300), Goal(150, 400))


def run(exp: Experiment):
    session = build_session(exp)
    t0 = time.perf_counter()
    try:
        result = session.run()
    finally:
        session.close()
    return result, time.perf_counter() - t0


def explorations(options: Options, seeds: list[int]) -> list[str]:
    lines = []
    for world in sorted(WORLDS.glob("*.toml")):
        rows = []
        for ideal, seed in [(True, 1)] + [(False, s) for s in seeds]:
            result, wall = run(Experiment(level="explore", world=world, ideal=ideal, seed=seed,
                                          max_time=None, options=options))
            report = dict(result.extra["exploration"], collisions=result.collisions,
                          contact_time=result.contact_time)
            rows.append((ideal, report, wall))
        ideal_report = rows[0][1]
        noisy = [r for i, r, _ in rows if not i]
        lines.append(
            f"  {world.stem:18s} ideal {'done' if ideal_report['complete'] else 'NOT '} "
            f"{ideal_report['time'] or 0:6.0f} s cover {ideal_report['coverage']:.3f} | noise "
            f"{sum(r['complete'] for r in noisy)}/{len(noisy)} done, median "
            f"{statistics.median(r['time'] or 0 for r in noisy):5.0f} s, cover "
            f"{statistics.median(r['coverage'] for r in noisy):.3f}, obstacles "
            f"{min(r['obstacles']['found'] for r in noisy)}/{noisy[0]['obstacles']['total']}"
            f", contacts {ideal_report['collisions']} ideal, "
            f"{statistics.median(r['collisions'] for r in noisy):.0f} median, in contact "
            f"{ideal_report['contact_time']:.1f} s ideal, "
            f"{statistics.median(r['contact_time'] for r in noisy):.1f} s median"
            f" | wall {sum(w for _, _, w in rows):5.1f} s")
    return lines


def goals(options: Options) -> list[str]:
    reached, times, errors = 0, [], []
    for seed, goal in enumerate(GOALS, start=1):
        result, _ = run(Experiment(level="goal", goal=goal, seed=seed, options=options))
        reached += result.outcome.value == "goal_reached"
        times.append(result.sim_time)
        pose = result.true_pose
        errors.append(((pose.x - goal.x) ** 2 + (pose.y - goal.y) ** 2) ** 0.5
                      if pose is not None else float("nan"))
    return [f"  goals: {reached}/{len(GOALS)} reached, median {statistics.median(times):.1f} s"
            f" (max {max(times):.1f} s), true distance from the goal median "
            f"{statistics.median(errors):.1f} mm (max {max(errors):.1f} mm)"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", default=",".join(PROFILES))
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--no-explore", action="store_true")
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    for model in args.models.split(","):
        options = Options(robot=RobotOptions(model=model))
        print(f"{PROFILES[model].title} ({model}):", flush=True)
        for line in goals(options) + ([] if args.no_explore else explorations(options, seeds)):
            print(line, flush=True)


if __name__ == "__main__":
    main()
