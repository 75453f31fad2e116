"""`mixer-py sweep`: one key of an airframe file from A to B in N steps, and a metric at
each step (attainable-set volumes and ACAI from analysis, hover power from sim.energy),
on all cores (docs/cli.md). The steps themselves are in sweep_steps."""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..airframe.load import read_body_file
from ..common.files import refuse_overwriting_inputs
from ..common.plotting import pyplot, save_figure
from .analyze import plot_target_problem
from .arguments import add_body_argument
from .base import Subcommands, fail
from .progress import terminal_progress
from .sweep_steps import METRICS, NEEDS_BODY, airframe_at, evaluate, read_document


def finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return value


def counting(least: int) -> Callable[[str], int]:
    def count(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if value < least:
            raise argparse.ArgumentTypeError(f"must be at least {least}, got {value}")
        return value

    return count


def add_sweep_parser(commands: Subcommands) -> None:
    sweep = commands.add_parser(
        "sweep",
        help="vary one key of an airframe file and evaluate a metric at each value",
        description="Set KEY (a dotted path into the airframe file: body.mass, "
        "propulsion.omega_max, rotors.*.gamma_y, rotors.2.l, rotors.NAME.l) to N values "
        "from A to B, read the file again at each, and evaluate a metric, on all cores.",
    )
    sweep.add_argument("airframe", metavar="AIRFRAME", help="airframe file (TOML)")
    sweep.add_argument("--param", required=True, metavar="KEY", help="dotted key to vary")
    sweep.add_argument("--from", dest="start", required=True, type=finite, metavar="A")
    sweep.add_argument("--to", dest="stop", required=True, type=finite, metavar="B")
    sweep.add_argument("--steps", required=True, type=counting(2), metavar="N",
                       help="number of values, A and B included (>= 2)")  # fmt: skip
    sweep.add_argument("--metric", choices=sorted(METRICS), default="force_volume",
                       help="what to evaluate (force_volume)")  # fmt: skip
    sweep.add_argument("--jobs", type=counting(1), default=None, metavar="J",
                       help="processes (default: one per core, at most one per step)")  # fmt: skip
    sweep.add_argument("--plot", metavar="FILE", default=None,
                       help="write the metric against the value (.png or .svg)")  # fmt: skip
    sweep.add_argument("--json", action="store_true", help="print JSON (stable keys)")
    add_body_argument(sweep)
    sweep.set_defaults(handler=run_sweep)


def run_sweep(args: argparse.Namespace) -> int:
    doc = read_document(args.airframe)
    if args.plot is not None:
        problem = plot_target_problem(args.plot)
        if problem:
            return fail(f"{args.plot}: {problem}")
        refuse_overwriting_inputs([args.plot], [args.airframe, args.body])
    values = [float(v) for v in np.linspace(args.start, args.stop, args.steps)]
    body = None if args.body is None else (read_body_file(args.body), args.body)
    airframes = [airframe_at(doc, args.param, v, args.airframe, body) for v in values]
    if args.metric in NEEDS_BODY and airframes[0].body is None:
        return fail(f"{args.airframe}: --metric {args.metric} needs a body (mass, inertia)")
    with terminal_progress(f"sweep {args.param}") as progress:
        results = evaluate(airframes, args.metric, args.jobs, progress)
    report = {"airframe": args.airframe, "param": args.param, "metric": args.metric,
              "unit": METRICS[args.metric], "values": values, "results": results}  # fmt: skip
    if args.plot is not None:
        plot_sweep(report, airframes[0].name, args.plot)
    print(json.dumps(report, indent=2) if args.json else sweep_text(report, airframes[0].name))
    return 0


def sweep_text(report: dict[str, Any], name: str) -> str:
    head, width = f"{report['metric']} [{report['unit']}]", max(16, len(report["param"]))
    lines = [f"{name}: {report['param']} from {report['values'][0]:g} to "
             f"{report['values'][-1]:g} in {len(report['values'])} steps  ({report['airframe']})",
             f"  {report['param']:>{width}}  {head}"]  # fmt: skip
    for value, result in zip(report["values"], report["results"], strict=True):
        shown = "n/a (no hover)" if result is None else f"{result:.6g}"
        lines.append(f"  {value:>{width}.6g}  {shown}")
    return "\n".join(lines)


def plot_sweep(report: dict[str, Any], name: str, output: str | Path) -> None:
    """The metric against the value (a gap where the metric does not exist)."""
    plt = pyplot()
    results: Sequence[float | None] = report["results"]
    figure, axes = plt.subplots(figsize=(7, 4.5))
    axes.plot(report["values"], [math.nan if r is None else r for r in results], "o-")
    axes.set_xlabel(report["param"])
    axes.set_ylabel(f"{report['metric']} [{report['unit']}]")
    axes.set_title(f"{name}: {report['metric']} against {report['param']}", fontsize=10)
    axes.grid(True, alpha=0.3)
    figure.tight_layout()
    save_figure(figure, output)
