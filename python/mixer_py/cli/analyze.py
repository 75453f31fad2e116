"""`mixer-py analyze`: attainable set, ACAI, hover authority and rotor failures
(docs/analysis.md, keys in docs/cli.md)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..airframe import load_airframe
from ..allocation.report import rounded
from ..analysis import analysis_report, analysis_text
from ..analysis.plot import plot_analysis
from .arguments import add_body_argument
from .base import Subcommands, fail

PLOT_SUFFIXES = (".png", ".svg")


def plot_target_problem(path: str) -> str:
    """Why a figure cannot go to path (checked before the work), or ''."""
    if Path(path).suffix.lower() not in PLOT_SUFFIXES:
        return "--plot writes .png or .svg files"
    if not Path(path).resolve().parent.is_dir():
        return "cannot write: no such folder"
    return ""


def add_analyze_parser(commands: Subcommands) -> None:
    analyze = commands.add_parser(
        "analyze",
        help="attainable set, ACAI, hover authority and rotor failures of an airframe",
        description="What the rotors can do: attainable-set volumes, the available control "
        "authority index, torque and force left while hovering, yaw at full thrust, and "
        "what is left after each single rotor failure (docs/analysis.md).",
    )
    analyze.add_argument("airframe", metavar="AIRFRAME", help="airframe file")
    analyze.add_argument("--json", action="store_true", help="print JSON (stable keys)")
    analyze.add_argument("--pairs", action="store_true", help="also every pair of failures")
    analyze.add_argument(
        "--plot", metavar="FILE", default=None,
        help="write slices of the attainable set to FILE (.png or .svg)",
    )  # fmt: skip
    add_body_argument(analyze)
    analyze.set_defaults(handler=run_analyze)


def run_analyze(args: argparse.Namespace) -> int:
    airframe = load_airframe(args.airframe, args.body)
    if args.plot is not None:
        problem = plot_target_problem(args.plot)
        if problem:
            return fail(f"{args.plot}: {problem}")
    report = analysis_report(airframe, pairs=args.pairs)
    if args.plot is not None:
        try:
            plot_analysis(airframe, args.plot)
        except (ValueError, OSError) as exc:
            return fail(exc)
    print(json.dumps(rounded(report), indent=2) if args.json else analysis_text(report))
    return 0
