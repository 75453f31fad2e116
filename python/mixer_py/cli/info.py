"""`mixer-py info`: the allocation matrix and what the frame can do (docs/cli.md)."""

from __future__ import annotations

import argparse
import json

from ..airframe import load_airframe
from ..allocation.report import info_report, info_text
from .arguments import add_body_argument
from .base import Subcommands


def add_info_parser(commands: Subcommands) -> None:
    info = commands.add_parser(
        "info",
        help="allocation matrix, rank, actuation class, hover and thrust-to-weight",
        description="Summarise one or more airframe files (native TOML or PX4 geometry).",
    )
    info.add_argument("airframes", nargs="+", metavar="AIRFRAME", help="airframe file(s)")
    info.add_argument(
        "--json", action="store_true",
        help="print JSON (an object for one airframe, a list for several)",
    )  # fmt: skip
    add_body_argument(info)
    info.set_defaults(handler=run_info)


def run_info(args: argparse.Namespace) -> int:
    reports = [info_report(load_airframe(path, args.body)) for path in args.airframes]
    if args.json:
        print(json.dumps(reports[0] if len(reports) == 1 else reports, indent=2))
    else:
        print("\n\n".join(info_text(r) for r in reports))
    return 0
