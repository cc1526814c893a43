"""The goal level on generated rooms: a goal behind every obstacle, reached or not.

Run on demand: `python benchmarks/bench_room_goals.py [--first N] [--count K] [--workers W]
[--margin MM] [--no-escape] [--robot MODEL]`. For each seed's room
(`exmor.khepera.twin.rooms`) it takes a goal behind every obstacle (`tests/session/behind_goals.py`: from the start through the
obstacle's centre, the first point beyond it clear of everything by the robot's radius +
MARGIN mm, default 30 as for the shipped worlds), and drives there with the shipped
`goal.rules` and avoid rules for at most 120 s, with ideal sensors and with the twin's
default noise (noise seed = room seed). Prints per mode the share reached (by the robot's
odometry, as the run reports it) and the share truly within 30 mm of the goal
(`exmor.session.report.TRULY_THERE_MM`), the median time, the contacts and the time spent in contact, and every goal missed (or
reached only by the odometry) with the last stall the run recorded; asserts nothing.
`--robot` drives another model's twin (`khepera2`, `epuck`); its goals keep the same
clearance beside its larger body (MARGIN grows by the difference of the radii).
"""

from __future__ import annotations

import argparse
import multiprocessing
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench_stalls import run  # noqa: E402  (benchmarks/ is the script's folder)

from exmor.body import KHEPERA_I  # noqa: E402
from exmor.khepera.profiles import PROFILES, robot_profile  # noqa: E402
from exmor.khepera.twin.rooms import generate_room  # noqa: E402
from exmor.session.experiment import default_rules  # noqa: E402
from exmor.session.report import TRULY_THERE_MM  # noqa: E402
from tests.session.behind_goals import goals_behind  # noqa: E402

MAX_TIME = 120.0


def room_goals(job: tuple[int, bool, float, bool, str]) -> list[dict]:
    """Every goal behind an obstacle of room `seed`, driven to once."""
    seed, ideal, margin, escape, model = job
    room = generate_room(seed)
    runs = []
    margin += robot_profile(model).body.radius - KHEPERA_I.radius
    for index, goal in goals_behind(room, margin=margin):
        result = run(room, goal, default_rules("goal.rules"), escape=escape, seed=seed,
                     max_time=MAX_TIME, ideal=ideal, model=model)
        stalls = result.extra.get("stalls", [])
        runs.append({"seed": seed, "obstacle": index, "goal": (goal.x, goal.y),
                     "reached": result.outcome.value == "goal_reached",
                     "time": result.sim_time, "contacts": result.collisions,
                     "contact_time": result.contact_time,
                     "error": result.goal_error["distance"],
                     "stall": stalls[-1]["text"] if stalls else None})
    return runs


def summary(mode: str, runs: list[dict]) -> list[str]:
    reached = [r for r in runs if r["reached"]]
    truly = [r for r in reached if r["error"] <= TRULY_THERE_MM]
    times = [r["time"] for r in reached]
    contacts = [r["contacts"] for r in runs]
    touching = [r["contact_time"] for r in runs]
    lines = [f"{mode}: reached {len(reached)}/{len(runs)} = {len(reached) / len(runs):.1%}, "
             f"truly (within {TRULY_THERE_MM:g} mm) {len(truly)}/{len(runs)}; median time "
             f"{statistics.median(times) if times else 0:.1f} s; contacts mean "
             f"{statistics.mean(contacts):.2f}, max {max(contacts)}; in contact mean "
             f"{statistics.mean(touching):.2f} s, max {max(touching):.2f} s"]
    for r in runs:
        if not r["reached"] or r["error"] > TRULY_THERE_MM:
            x, y = r["goal"]
            what = "missed" if not r["reached"] else f"believed reached, {r['error']:.0f} mm off"
            lines.append(f"  {what}: room {r['seed']} obstacle[{r['obstacle']}] goal "
                         f"{x:.0f},{y:.0f}: {r['stall'] or 'no stall recorded'}")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--first", type=int, default=23000)
    parser.add_argument("--count", type=int, default=60)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--margin", type=float, default=30.0)
    parser.add_argument("--no-escape", dest="escape", action="store_false")
    parser.add_argument("--robot", default="khepera1", choices=tuple(PROFILES))
    args = parser.parse_args()
    seeds = range(args.first, args.first + args.count)
    print(f"{robot_profile(args.robot).title}, rooms {seeds[0]}..{seeds[-1]}, goals clear by "
          f"the radius + {args.margin:g} mm, escape {'on' if args.escape else 'off'}, "
          f"{MAX_TIME:.0f} s each")
    for ideal in (True, False):
        jobs = [(seed, ideal, args.margin, args.escape, args.robot) for seed in seeds]
        with multiprocessing.Pool(args.workers) as pool:
            runs = [run for chunk in pool.map(room_goals, jobs) for run in chunk]
        print("\n".join(summary("ideal" if ideal else "noisy", runs)))


if __name__ == "__main__":
    main()
