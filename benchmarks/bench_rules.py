"""Rule-language figures: evaluation per tick, compiling a file, re-binding named values.

Run on demand: `python benchmarks/bench_rules.py [--repeat N]`. Prints figures and asserts
nothing (shared, noisy machines: compare runs on one machine). Target: one evaluation of the
paper's Figure 8a under 10 µs.

1. µs per evaluation of Figure 8a, on its longest path (3 rules) and its shortest (2).
2. µs per evaluation of a 50-rule program whose every tick walks all 50 rules.
3. ms to parse, check and compile a 1,000-line file; µs to re-bind it to new named values.
"""

from __future__ import annotations

import argparse
import timeit
from pathlib import Path

from exmor.language import DEFAULT_NAMES
from exmor.rules import compile_rules, format_program

ROOT = Path(__file__).resolve().parents[1]
FIGURE_8A = (ROOT / "examples" / "rules" / "fig8a_move_while_turning.rules").read_text()


def fifty_rules() -> str:
    """A chain of 50 rules; with ir0 = 1000 every tick tests all of them (worst case)."""
    lines = [f"{i}: ir0<{i + 1}, ir{i % 8}<far; v=slow, phi=r_slow; #{i + 1}" for i in range(49)]
    lines.append("49: ir0<50; v=fast; v=slow, phi=l_slow")
    return "\n".join(lines) + "\n"


def thousand_lines() -> str:
    """1,000 lines: rules with two tests and both outcomes, comments and blank lines."""
    lines: list[str] = []
    number = 0
    while len(lines) < 999:
        lines.append(f"{number}: ir{number % 8}<close, alpha>pos_small; v=slow, phi=r_fast; "
                     f"#{number + 1}  // rule {number}")
        number += 1
        if number % 10 == 0 and len(lines) < 997:
            lines += ["", f"// block {number // 10}"]
    lines.append(f"{number}: rho<near; v=0; v=fast")
    return "\n".join(lines) + "\n"


def per_call_us(func, repeat: int) -> float:
    """Best of five timings of `repeat` calls, in µs per call."""
    return min(timeit.repeat(func, number=repeat, repeat=5)) / repeat * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=100_000, help="calls per timing")
    args = parser.parse_args()
    n = args.repeat

    fig8a = compile_rules(FIGURE_8A, "fig8a", level="goal").program
    far_left = {"rho": 500.0, "alpha": -30.0, "beta": 0.0, "v": 0.0, "phi": 0.0}
    near_right = {"rho": 50.0, "alpha": 30.0, "beta": 0.0, "v": 0.0, "phi": 0.0}
    assert fig8a.evaluate(far_left).visited == (0, 3, 4)
    long_path = per_call_us(lambda: fig8a.evaluate(far_left), n)
    short_path = per_call_us(lambda: fig8a.evaluate(near_right), n)
    print(f"Figure 8a, 3 rules visited : {long_path:6.2f} µs per evaluation "
          f"(target < 10 µs: {10 / long_path:.0f}x margin)")
    print(f"Figure 8a, 2 rules visited : {short_path:6.2f} µs per evaluation")

    fifty = compile_rules(fifty_rules(), "fifty").program
    inputs = {f"ir{i}": 1000.0 for i in range(8)}
    assert len(fifty.evaluate(inputs).visited) == 50
    chain = per_call_us(lambda: fifty.evaluate(inputs), n // 10)
    print(f"50 rules, all 50 visited   : {chain:6.2f} µs per evaluation")

    text = thousand_lines()
    result = compile_rules(text, "thousand")
    assert result.program is not None and len(text.splitlines()) == 1000
    compile_ms = per_call_us(lambda: compile_rules(text, "thousand"), 20) / 1000
    print(f"1,000-line file            : {compile_ms:6.2f} ms to parse, check and compile "
          f"({len(result.program.rules)} rules)")
    names = DEFAULT_NAMES.with_value("ir", "close", 45)
    rebind_us = per_call_us(lambda: result.program.rebind(names), 20)
    print(f"1,000-line file            : {rebind_us / 1000:6.2f} ms to re-bind new named values")
    format_ms = per_call_us(lambda: format_program(result.program), 20) / 1000
    print(f"1,000-line file            : {format_ms:6.2f} ms to format")


if __name__ == "__main__":
    main()
