"""Machine instructions per goal tick and per exchange: a figure the machine's load cannot move.

Run on demand: `python benchmarks/bench_instructions.py` (needs valgrind; takes a few
minutes, since everything runs some 50 times slower under it). Prints figures; asserts
nothing.

On a shared machine wall and CPU times vary by 15-25 % from one minute to the next, more
than most single changes save. Callgrind counts the instructions a process executes, the
same on every run of the same code but for about 1 % (hash randomisation is switched
off; what is left comes from addresses and the garbage collector), so two commits can be
compared to a few per cent: check each out (a `git worktree`) and run this in it.
Each figure is the difference between a process that does the work and one that only
starts and imports, divided by the ticks or exchanges done.

1. A goal tick: Figure 7a, Figure 8a and the smooth goal rules to goal 350,350 on the open
   arena, seed 1, with noise (the class exercise's kind of run).
2. One exchange of N, H and D with the robot at rest in several_obstacles.toml (N there sees
   a wall, so its rays are cast).
3. One map update (a view of 8 readings, 5 mm cells, the ticks of bench_maps.py) per
   method, the views applied as a map applies them (together, when it is read).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from exmor.maps import METHODS

ROOT = Path(__file__).resolve().parents[1]
RULES = ("fig7a_turn_then_go.rules", "fig8a_move_while_turning.rules", "goal_smooth.rules")
WORLD = ROOT / "examples" / "worlds" / "several_obstacles.toml"

GOAL_RUNS = """
import sys
from pathlib import Path
from exmor.behaviours.percept import Goal
from exmor.session.experiment import Experiment, build_session
ticks = 0
for name in sys.argv[1:]:
    session = build_session(Experiment(level="goal", goal=Goal.parse("350,350"), seed=1,
                                       goal_file=Path(name), max_time=60))
    ticks += session.run().ticks
    session.close()
print("ticks", ticks)
"""

EXCHANGES = """
import sys
from exmor.clock import SimClock
from exmor.khepera.ports import connect
letter, count, world = sys.argv[1], int(sys.argv[2]), sys.argv[3]
robot = connect(f"ksim://?world={world}&seed=1&noise=1", baud=9600, clock=SimClock())
robot.set_position(0, 0)
for _ in range(count):
    if letter == "D":
        robot.set_speed(0, 0)
    else:
        robot.command(letter)
"""

MAP_UPDATES = """
import sys
sys.path.insert(0, "benchmarks")
from bench_maps import ticks
from exmor.maps import make_map
method, count, made = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
views = ticks(made)  # the same views made in both processes: only the updates differ
grid = make_map(method)
for view in views[:count]:
    grid.update(view)
grid.flush()
"""


def instructions(script: str, *args: str) -> tuple[int, str]:
    """(instructions executed, stdout) of `python -c script args` under callgrind."""
    env = {**os.environ, "PYTHONHASHSEED": "0", "PYTHONPATH": str(ROOT),
           "OPENBLAS_NUM_THREADS": "1"}  # an idle BLAS thread's spinning is counted too
    done = subprocess.run(
        ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", sys.executable,
         "-c", script, *args], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    found = re.search(r"Collected : (\d+)", done.stderr)
    if found is None:
        raise RuntimeError(f"callgrind printed no count:\n{done.stderr[-2000:]}")
    return int(found.group(1)), done.stdout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--exchanges", type=int, default=2000, help="exchanges per letter")
    parser.add_argument("--updates", type=int, default=1000, help="map updates per method")
    args = parser.parse_args()
    if shutil.which("valgrind") is None:
        sys.exit("bench_instructions needs valgrind (e.g. apt install valgrind)")
    rules = [str(ROOT / "examples" / "rules" / name) for name in RULES]
    start, _ = instructions(GOAL_RUNS)
    total, out = instructions(GOAL_RUNS, *rules)
    ticks = int(out.split()[-1])
    print(f"goal tick: {(total - start) / ticks / 1e6:.3f} M instructions "
          f"({ticks} ticks of three goal runs)")
    for letter in ("N", "H", "D"):
        few, _ = instructions(EXCHANGES, letter, "10", str(WORLD))
        many, _ = instructions(EXCHANGES, letter, str(10 + args.exchanges), str(WORLD))
        print(f"{letter} exchange, robot at rest: {(many - few) / args.exchanges / 1e3:.0f} k "
              "instructions")
    for method in METHODS:
        made = str(200 + args.updates)
        few, _ = instructions(MAP_UPDATES, method, "200", made)
        many, _ = instructions(MAP_UPDATES, method, made, made)
        print(f"map update, {method}: {(many - few) / args.updates / 1e3:.0f} k instructions")


if __name__ == "__main__":
    main()
