"""Stalls and the goal level's escape: the figures docs/behaviours.md (section 11) quotes.

Run on demand: `python benchmarks/bench_stalls.py [FIRST_SEED [SEEDS]]` (default: seeds
10..19). Prints figures; asserts nothing.

1. The issue's vertex case (several_obstacles, goal 330,-420, goal_smooth.rules), with the
   escape and without: reached, time to the goal, contacts, stalls.
2. A goal behind every obstacle of every shipped world (chosen from the geometry as
   tests/session/behind_goals.py does, clear of everything by the radius + 30 mm), with the
   shipped goal rules, with and without the escape, 120 s each.
"""

from __future__ import annotations

import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from exmor.behaviours.percept import Goal  # noqa: E402
from exmor.khepera.twin.world_file import load_world  # noqa: E402
from exmor.session.experiment import Experiment, build_session, default_rules  # noqa: E402
from exmor.session.options import Options  # noqa: E402
from tests.session.behind_goals import goals_behind  # noqa: E402

WORLDS = ROOT / "examples" / "worlds"


def run(world, goal: Goal, rules: Path, *, escape: bool, seed: int, max_time: float,
        ideal: bool = False, model: str = "khepera1"):
    """One goal run; `world` a file or a World made in code (bench_room_goals.py), on the
    twin of robot `model`."""
    options = Options()
    options = options.replace(goal=options.goal.replace(escape=escape),
                              robot=options.robot.replace(model=model))
    session = build_session(Experiment(level="goal", world=world, goal=goal, seed=seed,
                                       ideal=ideal, goal_file=rules, options=options,
                                       max_time=max_time))
    try:
        return session.run()
    finally:
        session.close()


def report(label: str, results: list) -> None:
    reached = [r for r in results if r.outcome.value == "goal_reached"]
    contacts = [r.collisions for r in results]
    stalls = [len(r.extra.get("stalls", [])) for r in results]
    times = [r.sim_time for r in reached]
    median = f"{statistics.median(times):.1f} s" if times else "-"
    print(f"  {label:34s} reached {len(reached):3d}/{len(results):<3d} median time {median:>7s}"
          f"  contacts mean {statistics.mean(contacts):5.1f} max {max(contacts):3d}"
          f"  runs with a stall {sum(1 for s in stalls if s):3d}")


def main() -> None:
    first = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    seeds = range(first, first + count)
    print(f"seeds {first}..{first + count - 1}")
    smooth = ROOT / "examples" / "rules" / "goal_smooth.rules"
    print("1. vertex case: several_obstacles, goal 330,-420, goal_smooth.rules, 60 s")
    for escape in (True, False):
        results = [run(WORLDS / "several_obstacles.toml", Goal(330, -420), smooth,
                       escape=escape, seed=seed, max_time=60.0) for seed in seeds]
        report(f"escape {'on' if escape else 'off'}", results)
    print("2. a goal behind every obstacle (shipped goal.rules, 120 s)")
    cases = []
    for world_file in sorted(WORLDS.glob("*.toml")):
        for index, goal in goals_behind(load_world(world_file), margin=30.0):
            cases.append((world_file, index, goal))
    for escape in (True, False):
        everything = []
        for world_file, index, goal in cases:
            results = [run(world_file, goal, default_rules("goal.rules"), escape=escape,
                           seed=seed, max_time=120.0) for seed in seeds]
            everything += results
            report(f"{world_file.stem} obstacle[{index}] {'on' if escape else 'off'}", results)
        report(f"ALL, escape {'on' if escape else 'off'}", everything)


if __name__ == "__main__":
    main()
