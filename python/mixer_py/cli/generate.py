"""`mixer-py generate`: an airframe's mixer tables as a C++ header or JSON."""

from __future__ import annotations

import argparse

from ..common.files import refuse_overwriting_inputs
from ..tables import FORMATS, NORMALIZATIONS, generate_file
from .base import Subcommands, fail


def add_generate_parser(commands: Subcommands) -> None:
    generate = commands.add_parser(
        "generate",
        help="write the mixer tables of an airframe as a C++ header or JSON",
        description="Generate mixer tables (docs/mixer.md section 1, docs/normalization.md).",
    )
    generate.add_argument("airframe", metavar="AIRFRAME", help="airframe file")
    generate.add_argument("--format", required=True, choices=FORMATS, help="output format")
    generate.add_argument("-o", "--output", required=True, metavar="FILE", help="output file")
    generate.add_argument(
        "--frame", choices=("flu", "frd"), default=None,
        help="sign convention of pitch, yaw, fy (default: flu; frd with the PX4 normalizations)",
    )  # fmt: skip
    generate.add_argument(
        "--normalize", choices=NORMALIZATIONS, default="native",
        help="what one command unit means (default: native)",
    )  # fmt: skip
    generate.add_argument(
        "--failure-tables", action="store_true",
        help="also one table per single rotor failure: the others' pseudo-inverse, healthy "
        "scales (for clip and px4: mixer::FailoverMixer)",
    )  # fmt: skip
    generate.set_defaults(handler=run_generate)


def run_generate(args: argparse.Namespace) -> int:
    """Write the file atomically; bad input or an unwritable FILE: message, status 2."""
    try:
        refuse_overwriting_inputs([args.output], [args.airframe])
        generate_file(args.airframe, args.output, args.format, args.frame, args.normalize,
                      args.failure_tables)  # fmt: skip
    except (ValueError, OSError) as exc:
        return fail(exc)
    return 0
