"""Closed-loop speed: a 10 s scenario at 1 kHz with the C++ mixer and plant in the loop.

Usage: python3 bench/bench_closed_loop.py [--scenario hover] [--airframe airframes/fx6.toml]
       [--algorithm px4] [--duration 10] [--runs 5]
Prints the median wall time over the runs and the real-time factor (simulated s per wall
s); the target on the 2-core development machine is >= 50x (docs/simulation.md).
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import replace

from mixer_py.mixer import ALGORITHMS
from mixer_py.sim.loop import ExitStatus, run_closed_loop
from mixer_py.sim.scenarios import scenario

TARGET_FACTOR = 50.0  # issue 12: aerodynamics on, still >= 50x


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="hover")
    parser.add_argument("--airframe", default=None, help="airframe file (the scenario's own)")
    parser.add_argument("--algorithm", default="px4", choices=ALGORITHMS)
    parser.add_argument("--duration", type=float, default=10.0, help="simulated s (10)")
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    chosen = scenario(args.scenario, args.airframe, args.algorithm, rate=1000.0)
    chosen = replace(chosen, duration=args.duration)
    run_closed_loop(replace(chosen, duration=0.1))  # warm-up: imports, first allocations
    walls = []
    for _ in range(args.runs):
        start = time.perf_counter()
        result = run_closed_loop(chosen)
        walls.append(time.perf_counter() - start)
        if result.status is not ExitStatus.COMPLETED:
            print(f"{chosen.name}: {result.status.value}")
            return 1
    median = statistics.median(walls)
    cycles = len(result.times)
    print(f"{chosen.name} on {result.airframe.name} ({chosen.algorithm}), {args.duration:g} s at "
          f"1 kHz ({cycles} cycles): median {median * 1e3:.1f} ms over {args.runs} runs "
          f"({median / cycles * 1e6:.1f} us per cycle)")  # fmt: skip
    factor = args.duration / median
    verdict = "meets" if factor >= TARGET_FACTOR else "misses"
    print(f"real-time factor {factor:.1f}x ({verdict} the {TARGET_FACTOR:g}x target)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
