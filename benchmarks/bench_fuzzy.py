"""Fuzzy-controller figures: our evaluator beside scikit-fuzzy's compute().

Run on demand: `python benchmarks/bench_fuzzy.py [--repeat N]`. Prints figures and asserts
nothing (shared, noisy machines: compare runs on one machine). Target: our evaluation at
least 100 times faster than scikit-fuzzy's on the same controller.

The controllers are the shipped examples: goal_approach.fcl (2 inputs, 9 rules) and
wall_follow_left.fcl (3 inputs, 27 rules). Each evaluation gets the next of 200 seeded
random inputs. "ours" is `FuzzyProgram.evaluate` with its whole trace; scikit-fuzzy is a
`ControlSystemSimulation` (cache off, as inputs never repeat on a robot) given the inputs
and asked to `compute()`, with universes of 201 samples (a typical choice) and of 2001
(what the tests use as the reference).
"""

from __future__ import annotations

import argparse
import itertools
import math
import random
import timeit
from pathlib import Path

from exmor.fuzzy import compile_fcl, load_fcl
from exmor.fuzzy.reference import SkfuzzySystem

ROOT = Path(__file__).resolve().parents[1]
CONTROLLERS = (("goal_approach.fcl", "goal", "2 inputs,  9 rules"),
               ("wall_follow_left.fcl", "forward", "3 inputs, 27 rules"))


def random_inputs(count: int, seed: int = 1) -> list[dict[str, float]]:
    rng = random.Random(seed)
    inputs = []
    for _ in range(count):
        values = {f"ir{i}": rng.choice([math.inf, rng.uniform(5, 90)]) for i in range(8)}
        values.update(rho=rng.uniform(0, 500), alpha=rng.uniform(-180, 180), beta=0.0,
                      v=0.0, phi=0.0)
        inputs.append(values)
    return inputs


def per_call_us(call, inputs: list[dict[str, float]], repeat: int) -> float:
    """Best of five timings of `repeat` calls, in µs per call, cycling through `inputs`."""
    cycle = itertools.cycle(inputs)
    return min(timeit.repeat(lambda: call(next(cycle)), number=repeat, repeat=5)) / repeat * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5_000, help="our calls per timing")
    args = parser.parse_args()
    inputs = random_inputs(200)

    print(f"{'controller':24s} {'ours µs':>9s} {'skfuzzy µs (201)':>17s} {'ratio':>7s} "
          f"{'skfuzzy µs (2001)':>18s} {'ratio':>7s} {'max diff':>9s}")
    for name, level, shape in CONTROLLERS:
        program = load_fcl(ROOT / "examples" / "fuzzy" / name, level=level).program
        ours = per_call_us(program.evaluate, inputs, args.repeat)
        row = [f"{shape:24s}", f"{ours:9.1f}"]
        worst = 0.0
        for points in (201, 2001):
            system = SkfuzzySystem(program, points=points)
            theirs = per_call_us(system.outputs, inputs, max(20, args.repeat // 500))
            row += [f"{theirs:17.0f}" if points == 201 else f"{theirs:18.0f}",
                    f"{theirs / ours:6.0f}x"]
            for values in inputs[:50]:
                trace, reference = program.evaluate(values), system.outputs(values)
                for output in program.model.outputs:
                    if output.name in reference:
                        size = output.high - output.low
                        ours_value = trace.v if output.name == "v" else trace.phi
                        worst = max(worst, abs(ours_value - reference[output.name]) / size)
        print(" ".join(row), f"{worst:8.4%}")

    for name, level, _ in CONTROLLERS:
        text = (ROOT / "examples" / "fuzzy" / name).read_text(encoding="utf-8")
        ms = min(timeit.repeat(lambda: compile_fcl(text, name, level=level), number=20,
                               repeat=3)) / 20 * 1e3
        print(f"read, check and compile {name}: {ms:.1f} ms")


if __name__ == "__main__":
    main()
