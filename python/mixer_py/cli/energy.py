"""`mixer-py energy`: hover power, endurance and thrust-to-weight, side by side
(docs/simulation.md)."""

from __future__ import annotations

import argparse
import json

from ..airframe import load_airframe
from ..sim.energy import DEFAULT_EFFICIENCY, Battery, hover_power
from ..sim.report import energy_report, energy_text
from .arguments import add_body_argument, factor, fraction, positive
from .base import Subcommands, fail

DEFAULT_RADIUS = 0.1  # m, the propeller radius of RotorS firefly.xacro and hummingbird.xacro


def add_energy_parser(commands: Subcommands) -> None:
    energy = commands.add_parser(
        "energy",
        help="hover power, endurance and thrust-to-weight of airframes, side by side",
        description="Hover power (shaft k_tau |omega|^3, electrical / efficiency), "
        "momentum-theory figure of merit and battery endurance; the airframe's rotor radius, "
        "efficiency and [battery] where it gives them (docs/simulation.md).",
    )
    energy.add_argument("airframes", nargs="+", metavar="AIRFRAME", help="airframe file(s)")
    energy.add_argument(
        "--radius",
        type=positive,
        default=None,
        help="propeller radius in m for every rotor, for the figure of merit (default: each "
        f"rotor's radius, else {DEFAULT_RADIUS})",
    )
    battery = "a constant-voltage battery, replacing the airframe's [battery]"
    energy.add_argument("--battery-mah", type=positive, help=f"mAh (5000), {battery}")
    energy.add_argument("--battery-volts", type=positive, help=f"V (14.8, 4S), {battery}")
    energy.add_argument("--usable", type=fraction, help=f"usable fraction (0.8), {battery}")
    energy.add_argument(
        "--efficiency",
        type=fraction,
        default=None,
        help=f"motor and ESC efficiency (default: the airframe's, else {DEFAULT_EFFICIENCY})",
    )
    energy.add_argument(
        "--thrust-model-factor",
        type=factor,
        default=0.0,
        help="f of t = f y^2 + (1 - f) y, for the hover command (0)",
    )
    energy.add_argument("--json", action="store_true", help="print JSON (stable keys)")
    add_body_argument(energy)
    energy.set_defaults(handler=run_energy)


def run_energy(args: argparse.Namespace) -> int:
    flags = (args.battery_mah, args.battery_volts, args.usable)
    given = [default if flag is None else flag
             for flag, default in zip(flags, (5000.0, 14.8, 0.8), strict=True)]  # fmt: skip
    battery = Battery(*given)
    override = any(flag is not None for flag in flags)
    powers = []
    for path in args.airframes:
        airframe = load_airframe(path, args.body)
        try:
            power = hover_power(
                airframe, efficiency=args.efficiency, radius=args.radius,
                battery=battery if override or airframe.battery is None else None,
                thrust_model_factor=args.thrust_model_factor, default_radius=DEFAULT_RADIUS,
            )  # fmt: skip
        except ValueError as exc:
            return fail(str(exc))
        powers.append((airframe, power))
    report = energy_report(powers, args.radius, battery)
    print(json.dumps(report, indent=2) if args.json else energy_text(report))
    return 0
