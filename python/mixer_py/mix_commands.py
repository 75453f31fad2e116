"""The `mix` and `replay` subcommands of `mixer-py` (registered by cli.build_parser).

Bad input: one message on stderr naming the file and the column or key, exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from .airframe_file import load_airframe
from .errors import AirframeError
from .mixing import ALGORITHMS, MixerSettings, mix_csv
from .px4_log import LoggedMix, read_logged_mix
from .replay import ReplayResult, replay
from .tables import NORMALIZATIONS, Normalization, mixer_tables

EXIT_BAD_INPUT = 2


def _channels(text: str) -> list[int]:
    try:
        channels = [int(c) for c in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"want comma-separated integers, got {text!r}") from None
    if any(c < 0 for c in channels):
        raise argparse.ArgumentTypeError(f"channels are >= 0, got {text!r}")
    return channels


def add_mix_parsers(commands: argparse._SubParsersAction[Any]) -> None:
    mix = commands.add_parser(
        "mix", help="mix a CSV of commands with the C++ mixer",
        description="Mix commands (docs/mixer.md). Input columns: the table's axes; output: "
        "one column per rotor, then achieved_<axis>, then sat_<axis> (-1, 0, +1).",
    )  # fmt: skip
    mix.add_argument("airframe", metavar="AIRFRAME", help="airframe file")
    mix.add_argument("--input", required=True, metavar="CMDS.csv", help="commands")
    mix.add_argument("--output", required=True, metavar="OUT.csv", help="results")
    _mixer_options(mix, default_algorithm="px4")
    mix.add_argument("--frame", choices=("flu", "frd"), default=None, help="table frame")
    mix.add_argument("--normalize", choices=NORMALIZATIONS, default="native")
    mix.set_defaults(handler=run_mix)
    rep = commands.add_parser(
        "replay", help="replay a PX4 log's mixer inputs and compare with PX4's outputs",
        description="Replay a paired CSV (shared/reference/ulog format) or a .ulg file "
        "(docs/px4-parity.md).",
    )  # fmt: skip
    rep.add_argument("log", metavar="LOG", help="<tag>_paired.csv or .ulg")
    rep.add_argument("--airframe", metavar="AIRFRAME|PARAMS", default=None,
                     help="airframe, PX4 geometry or parameter file (default: the log's "
                     "CA_ROTOR* parameters)")  # fmt: skip
    _mixer_options(rep, default_algorithm=None)
    rep.add_argument("--normalize", choices=NORMALIZATIONS, default=None,
                     help="default: px4-ca for allocator logs, px4 for legacy logs")  # fmt: skip
    rep.add_argument("--motor-channels", type=_channels, default=None, metavar="I,J,...",
                     help="output channels of the motors in a .ulg (default 0..N-1)")  # fmt: skip
    rep.add_argument("--json", action="store_true", help="print JSON")
    rep.add_argument("--plot", metavar="OUT.png", default=None, help="logged vs replayed")
    rep.set_defaults(handler=run_replay)


def _mixer_options(parser: argparse.ArgumentParser, default_algorithm: str | None) -> None:
    parser.add_argument("--algorithm", choices=ALGORITHMS, default=default_algorithm)
    parser.add_argument("--airmode", type=int, choices=(0, 1, 2), default=None,
                        help="PX4's MC_AIRMODE (default 0; replay: the log's)")  # fmt: skip


def run_mix(args: argparse.Namespace) -> int:
    settings = MixerSettings(args.algorithm, args.airmode or 0)
    try:
        mix_csv(args.airframe, args.input, args.output, settings, args.frame, args.normalize)
    except (ValueError, OSError) as exc:  # AirframeError is a ValueError
        print(f"mixer-py: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


def replay_tables_source(args: argparse.Namespace, log: LoggedMix) -> Any:
    if args.airframe is not None:
        return load_airframe(args.airframe)
    if "CA_ROTOR_COUNT" not in log.params:
        raise AirframeError(log.path, "the log has no CA_ROTOR* parameters: give --airframe")
    from .px4_params import airframe_from_px4_params

    return airframe_from_px4_params(log.params, log.path)


def run_replay(args: argparse.Namespace) -> int:
    try:
        log = read_logged_mix(args.log, args.motor_channels)
        default: Normalization = "px4-ca" if log.flavour == "control-allocator" else "px4"
        tables = mixer_tables(
            replay_tables_source(args, log), normalization=args.normalize or default
        )
        result = replay(log, tables, args.algorithm, args.airmode)
        if args.plot:
            from .replay_plot import plot_replay

            plot_replay(log, result, tables.rotor_names, args.plot)
    except (ValueError, OSError) as exc:
        print(f"mixer-py: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(json.dumps(result.to_json(), indent=2) if args.json else replay_text(log, result))
    return 0


def replay_text(log: LoggedMix, result: ReplayResult) -> str:
    lines = [
        f"{log.path}: {log.flavour} log, {result.rows_compared} rows compared, "
        f"algorithm {result.algorithm}, airmode {result.airmode}",
        f"  saturation handling active in {100 * result.saturation_active_share:.1f} % of rows",
        "  motor   median |err|   p95 |err|    max |err|",
    ]
    e = result.errors
    for i, (med, p95, top) in enumerate(zip(e.median, e.p95, e.max, strict=True)):
        lines.append(f"  {i:>5}   {med:12.3g}  {p95:10.3g}  {top:11.3g}")
    others = ", ".join(f"{k} {v:.3g}" for k, v in result.others.items())
    lines.append(f"  max |err| by algorithm: {others}")
    return "\n".join(lines)
