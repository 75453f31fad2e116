"""The `mixer-py` command line. Bad input: one message on stderr, exit status 2."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from .airframe_file import load_airframe
from .errors import AirframeError
from .export import FORMATS, generate_file
from .mix_commands import add_mix_parsers
from .report import info_report, info_text
from .sim.commands import add_sim_parsers
from .tables import NORMALIZATIONS

EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="mixer-py",
        description="Generalized control allocation for multirotors (see README.md).",
    )
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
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
    info.set_defaults(handler=run_info)
    add_generate_parser(commands)
    add_sim_parsers(commands)
    add_mix_parsers(commands)
    return parser


def add_generate_parser(commands: argparse._SubParsersAction[_Parser]) -> None:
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
    generate.set_defaults(handler=run_generate)


def run_info(args: argparse.Namespace) -> int:
    reports = [info_report(load_airframe(path)) for path in args.airframes]
    if args.json:
        print(json.dumps(reports[0] if len(reports) == 1 else reports, indent=2))
    else:
        print("\n\n".join(info_text(r) for r in reports))
    return 0


def run_generate(args: argparse.Namespace) -> int:
    """Write the file atomically; bad input or an unwritable FILE: message, status 2."""
    try:
        generate_file(args.airframe, args.output, args.format, args.frame, args.normalize)
    except (ValueError, OSError) as exc:
        print(f"mixer-py: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        code: int = args.handler(args)
    except AirframeError as exc:
        print(f"mixer-py: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return code
