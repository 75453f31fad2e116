"""The `sim` and `energy` subcommands of `mixer-py` (registered by cli.build_parser).

Bad input (airframe, speed table, options): one message on stderr naming the file and the
column or option, exit status 2, no traceback. Usage: docs/simulation.md.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from ..airframe_file import load_airframe
from .energy import DEFAULT_EFFICIENCY, Battery, hover_power
from .motor import MotorModel
from .open_loop import SimInputError, read_speed_schedule, run_open_loop
from .report import energy_report, energy_text, sim_report, sim_text, write_trajectory_csv
from .vehicle import VehicleModel

EXIT_BAD_INPUT = 2
DEFAULT_RADIUS = 0.1  # m, the propeller radius of RotorS firefly.xacro and hummingbird.xacro


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"must be finite and > 0, got {text!r}")
    return value


def _fraction(text: str) -> float:
    value = _positive(text)
    if value > 1.0:
        raise argparse.ArgumentTypeError(f"must be in (0, 1], got {text!r}")
    return value


def _factor(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be in [0, 1], got {text!r}")
    return value


def add_sim_parsers(commands: argparse._SubParsersAction[Any]) -> None:
    """Register `sim` and `energy` on the subcommands of cli.build_parser."""
    sim = commands.add_parser(
        "sim",
        help="simulate the paper's nonlinear model under rotor speed commands (open loop)",
        description="Open-loop simulation (docs/simulation.md): RK4, motors with lag.",
    )
    sim.add_argument("airframe", metavar="AIRFRAME", help="airframe file")
    sim.add_argument(
        "--open-loop",
        required=True,
        metavar="SPEEDS.csv",
        help="CSV: column t (s) and one column per rotor name (rad/s), held",
    )
    sim.add_argument("--dt", type=_positive, default=0.001, help="time step in s (0.001)")
    sim.add_argument("--duration", type=_positive, help="s (default: up to the last row)")
    sim.add_argument(
        "--attitude",
        choices=("quaternion", "euler"),
        default="quaternion",
        help="attitude state (default quaternion: no gimbal lock)",
    )
    sim.add_argument(
        "--engine",
        choices=("python", "cpp"),
        default="python",
        help="python (the oracle, default) or the C++ plant (quaternion only)",
    )
    sim.add_argument(
        "--efficiency",
        type=_fraction,
        default=DEFAULT_EFFICIENCY,
        help=f"motor and ESC efficiency for the energy ({DEFAULT_EFFICIENCY})",
    )
    sim.add_argument("--output", metavar="TRAJ.csv", help="write the trajectory as CSV")
    sim.add_argument("--json", action="store_true", help="print JSON (stable keys)")
    sim.set_defaults(handler=run_sim)
    _add_energy_parser(commands)


def _add_energy_parser(commands: argparse._SubParsersAction[Any]) -> None:
    energy = commands.add_parser(
        "energy",
        help="hover power, endurance and thrust-to-weight of airframes, side by side",
        description="Hover power (shaft k_tau |omega|^3, electrical / efficiency), "
        "momentum-theory figure of merit and battery endurance (docs/simulation.md).",
    )
    energy.add_argument("airframes", nargs="+", metavar="AIRFRAME", help="airframe file(s)")
    energy.add_argument(
        "--radius",
        type=_positive,
        default=DEFAULT_RADIUS,
        help=f"propeller radius in m, for the figure of merit ({DEFAULT_RADIUS})",
    )
    energy.add_argument("--battery-mah", type=_positive, default=5000.0, help="mAh (5000)")
    energy.add_argument("--battery-volts", type=_positive, default=14.8, help="V (14.8, 4S)")
    energy.add_argument("--usable", type=_fraction, default=0.8, help="usable fraction (0.8)")
    energy.add_argument(
        "--efficiency",
        type=_fraction,
        default=DEFAULT_EFFICIENCY,
        help=f"motor and ESC efficiency ({DEFAULT_EFFICIENCY})",
    )
    energy.add_argument(
        "--thrust-model-factor",
        type=_factor,
        default=0.0,
        help="f of t = f y^2 + (1 - f) y, for the hover command (0)",
    )
    energy.add_argument("--json", action="store_true", help="print JSON (stable keys)")
    energy.set_defaults(handler=run_energy)


def _fail(message: str) -> int:
    print(f"mixer-py: error: {message}", file=sys.stderr)
    return EXIT_BAD_INPUT


def run_sim(args: argparse.Namespace) -> int:
    airframe = load_airframe(args.airframe)
    if args.engine == "cpp" and args.attitude != "quaternion":
        return _fail("--engine cpp integrates a quaternion attitude: use --attitude quaternion")
    try:
        model = VehicleModel.from_airframe(airframe)
        motors = MotorModel.from_airframe(airframe)
        schedule = read_speed_schedule(args.open_loop, model.rotor_names)
        trajectory = run_open_loop(
            model, motors, schedule, args.dt, args.attitude, args.duration, args.engine
        )
        if args.output:
            write_trajectory_csv(args.output, airframe, trajectory)
    except (SimInputError, ValueError) as exc:
        return _fail(str(exc))
    except OSError as exc:
        return _fail(f"{args.output}: cannot write: {exc.strerror or exc}")
    settings = {"dt": args.dt, "attitude": args.attitude, "engine": args.engine,
                "speeds_file": args.open_loop, "output": args.output}  # fmt: skip
    report = sim_report(airframe, trajectory, settings, args.efficiency)
    print(json.dumps(report, indent=2) if args.json else sim_text(report))
    return 0


def run_energy(args: argparse.Namespace) -> int:
    battery = Battery(args.battery_mah, args.battery_volts, args.usable)
    powers = []
    for path in args.airframes:
        airframe = load_airframe(path)
        try:
            power = hover_power(
                airframe, efficiency=args.efficiency, radius=args.radius, battery=battery,
                thrust_model_factor=args.thrust_model_factor,
            )  # fmt: skip
        except ValueError as exc:
            return _fail(str(exc))
        powers.append((airframe, power))
    report = energy_report(powers, args.radius, battery)
    print(json.dumps(report, indent=2) if args.json else energy_text(report))
    return 0
