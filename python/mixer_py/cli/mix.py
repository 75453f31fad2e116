"""`mixer-py mix`: a CSV of commands through the C++ mixer (docs/cli.md)."""

from __future__ import annotations

import argparse

from ..airframe import load_airframe
from ..common.files import refuse_overwriting_inputs
from ..mixer import ALGORITHMS, MixerSettings, mix_csv
from ..tables import NORMALIZATIONS
from .arguments import factor, rotor_indices, rotors
from .base import Subcommands, fail


def add_mix_parser(commands: Subcommands) -> None:
    mix = commands.add_parser(
        "mix", help="mix a CSV of commands with the C++ mixer",
        description="Mix commands (docs/mixer.md). Input columns: the table's axes; output: "
        "one column per rotor, then achieved_<axis>, then sat_<axis> (-1, 0, +1).",
    )  # fmt: skip
    mix.add_argument("airframe", metavar="AIRFRAME", help="airframe file")
    mix.add_argument("--input", required=True, metavar="CMDS.csv", help="commands")
    mix.add_argument("--output", required=True, metavar="OUT.csv", help="results")
    add_mixer_options(mix, default_algorithm="prioritized")
    mix.add_argument("--frame", choices=("flu", "frd"), default=None, help="table frame")
    mix.add_argument("--normalize", choices=NORMALIZATIONS, default="native")
    mix.add_argument("--budget", type=factor, metavar="B",
                     help="prioritized: thrust up to d_t + B (1 - d_t), [0, 1] (1)")  # fmt: skip
    mix.add_argument("--yaw-reserve", type=factor, metavar="R",
                     help="prioritized: yaw kept to R before thrust, [0, 1] (0)")  # fmt: skip
    mix.add_argument("--failed", type=rotors, metavar="ROTOR[,ROTOR...]",
                     help="failed rotors (names or 0-based indices): they output 0")  # fmt: skip
    mix.add_argument("--failure-tables", action="store_true",
                     help="clip, px4, px4-ca: one --failed rotor is mixed with its failure "
                     "table (the others' pseudo-inverse; docs/mixer.md section 6)")  # fmt: skip
    mix.set_defaults(handler=run_mix)


def add_mixer_options(parser: argparse.ArgumentParser, default_algorithm: str | None) -> None:
    """--algorithm and --airmode, shared by `mix` and `replay`."""
    default = default_algorithm or "the log's flavour, px4 or px4-ca"
    parser.add_argument("--algorithm", choices=ALGORITHMS, default=default_algorithm,
                        help=f"default: {default}")  # fmt: skip
    parser.add_argument("--airmode", type=int, choices=(0, 1, 2), default=None,
                        help="PX4's MC_AIRMODE (default 0; replay: the log's)")  # fmt: skip


def prioritized_settings(args: argparse.Namespace) -> MixerSettings:
    """--algorithm, --airmode, --budget and --yaw-reserve (the last two: prioritized only)."""
    given = [f"--{n.replace('_', '-')}" for n in ("budget", "yaw_reserve")
             if getattr(args, n) is not None]  # fmt: skip
    if given and args.algorithm != "prioritized":
        raise ValueError(f"{', '.join(given)}: for --algorithm prioritized only")
    budget = 1.0 if args.budget is None else args.budget
    reserve = 0.0 if args.yaw_reserve is None else args.yaw_reserve
    return MixerSettings(args.algorithm, args.airmode or 0, budget=budget, yaw_reserve=reserve)


def run_mix(args: argparse.Namespace) -> int:
    try:
        settings = prioritized_settings(args)
        if args.failure_tables and settings.algorithm == "prioritized":
            raise ValueError("--failure-tables: for --algorithm clip, px4 or px4-ca (prioritized "
                             "is exact for any failed rotor without them)")  # fmt: skip
        refuse_overwriting_inputs([args.output], [args.airframe, args.input])
        failed = () if args.failed is None else rotor_indices(
            load_airframe(args.airframe).rotor_names, args.failed, args.airframe)  # fmt: skip
        mix_csv(args.airframe, args.input, args.output, settings, args.frame, args.normalize,
                failed, args.failure_tables)  # fmt: skip
    except (ValueError, OSError) as exc:  # AirframeError is a ValueError
        return fail(exc)
    return 0
