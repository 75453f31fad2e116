"""`mixer-py sim AIRFRAME --scenario NAME --monte-carlo N [--seed S] [--jobs J]`: N runs
of the scenario with the plant, wind and sensors drawn within sim.monte_carlo.BOUNDS, on
all cores, a progress bar on a terminal, and the percentiles (p5, p50, p95) of every
metric, the counts of the boolean ones and, with --plot, box plots (docs/simulation.md,
"Monte-Carlo runs"). The scenario options (--algorithm, --rate, --failed, --wind, ...)
apply to every run."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from ..common.files import refuse_overwriting_inputs
from ..sim.monte_carlo import BOUNDS, MAX_RUNS, NOISE, run_batch
from ..sim.monte_carlo_summary import plot_summary, summary, summary_text
from ..sim.scenarios import Scenario
from .analyze import plot_target_problem
from .progress import terminal_progress
from .sim_run import given_options, print_report, run_errors
from .sweep import counting

OPTIONS = ("monte_carlo", "seed", "jobs")


def add_monte_carlo_options(sim: argparse.ArgumentParser) -> None:
    sim.add_argument("--monte-carlo", type=counting(1), metavar="N",
                     help=f"scenario: N runs (1-{MAX_RUNS}) with mass, inertia, aerodynamics, "
                     "wind and sensor noise drawn within stated bounds")  # fmt: skip
    sim.add_argument("--seed", type=counting(0), metavar="S",
                     help="--monte-carlo: the seed of the draws (0)")  # fmt: skip
    sim.add_argument("--jobs", type=counting(1), metavar="J",
                     help="--monte-carlo: processes (default: one per core)")  # fmt: skip


def misuse(args: argparse.Namespace) -> str:
    """Why the Monte-Carlo options cannot be used as given, or ''."""
    given = given_options(args, OPTIONS)
    if not given:
        return ""
    if args.scenario is None:
        return f"{', '.join(given)}: for --scenario only, not with --open-loop"
    if args.monte_carlo is None:
        return f"{', '.join(given)}: for --monte-carlo only"
    if args.monte_carlo > MAX_RUNS:
        return f"--monte-carlo: at most {MAX_RUNS} runs, got {args.monte_carlo}"
    if args.plot is not None and (problem := plot_target_problem(args.plot)):
        return f"{args.plot}: {problem}"
    return ""


def run_monte_carlo(args: argparse.Namespace, chosen: Callable[[], Scenario]) -> int:
    """The runs of the scenario chosen() builds from the options; print, plot when asked."""
    refuse_overwriting_inputs([args.plot], [args.airframe, args.body])  # main: exit 2
    seed = 0 if args.seed is None else args.seed
    with run_errors(args.plot) as outcome:
        scenario = chosen()
        with terminal_progress(f"sim {scenario.name} --monte-carlo", " runs") as progress:
            runs = run_batch(scenario, args.monte_carlo, seed, args.jobs, progress,
                             args.efficiency)  # fmt: skip
        report = monte_carlo_report(scenario, seed, runs)
        if args.plot:
            plot_summary(report, args.plot)
    if outcome.failed is not None:
        return outcome.failed
    return print_report(args, report, summary_text)


def monte_carlo_report(scenario: Scenario, seed: int, runs: list[dict[str, Any]]) -> (
    dict[str, Any]):  # fmt: skip
    """What `--json` prints: the scenario, the bounds, the summary and every run."""
    bounds = {name: {"distribution": "uniform", "low": b.low, "high": b.high, "unit": b.unit}
              for name, b in BOUNDS.items()}  # fmt: skip
    noise = {"distribution": "normal, zero mean", "position_sigma": NOISE.position,
             "velocity_sigma": NOISE.velocity, "attitude_sigma": NOISE.attitude,
             "rate_sigma": NOISE.rate}  # fmt: skip
    airframe = scenario.loaded_airframe()
    return {"scenario": scenario.name, "airframe": airframe.name,
            "airframe_file": scenario.airframe, "algorithm": scenario.algorithm,
            "rate": scenario.rate, "duration": scenario.duration, "runs": len(runs),
            "seed": seed, "bounds": bounds, "sensor_noise": noise, **summary(runs),
            "per_run": runs}  # fmt: skip
