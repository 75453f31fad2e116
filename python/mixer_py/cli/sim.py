"""`mixer-py sim`: open loop (`--open-loop SPEEDS.csv`) or a closed-loop scenario
(`--scenario NAME`, the two exclude each other). Bad input (airframe, speed table,
scenario, options): one message on stderr naming the file and the column, scenario or
option, exit status 2, no traceback. Usage: docs/simulation.md.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from dataclasses import replace

from ..airframe import load_airframe
from ..common.files import refuse_overwriting_inputs
from ..mixer import ALGORITHMS
from ..sim.energy import DEFAULT_EFFICIENCY
from ..sim.loop import RATE_RANGE, check_loop_flyable, run_closed_loop
from ..sim.metrics import report as scenario_report
from ..sim.metrics import report_text as scenario_text
from ..sim.motor import MotorModel
from ..sim.open_loop import Engine, read_speed_schedule, run_open_loop
from ..sim.plots import plot_run
from ..sim.report import sim_report, sim_text, write_trajectory_csv
from ..sim.scenarios import FAILURE_KINDS, SCENARIOS, MotorFailure, Scenario, scenario
from ..sim.vehicle import Attitude, VehicleModel
from ..sim.wind import TURBULENCE_LEVELS, Turbulence, Wind
from .arguments import add_body_argument, fraction, non_negative, positive, rotor_indices, rotors
from .base import Subcommands, fail
from .progress import Progress, terminal_progress
from .sim_monte_carlo import add_monte_carlo_options, misuse, run_monte_carlo
from .sim_run import given_options, print_report, run_errors


def rate(text: str) -> float:
    value = positive(text)
    if not RATE_RANGE[0] <= value <= RATE_RANGE[1]:
        raise argparse.ArgumentTypeError(
            f"must be in {RATE_RANGE[0]:g}-{RATE_RANGE[1]:g} Hz, got {text!r}"
        )
    return value


def wind_velocity(text: str) -> tuple[float, float, float]:
    """VX,VY,VZ: the steady wind in m/s, earth frame (z up)."""
    try:
        vx, vy, vz = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"want VX,VY,VZ in m/s, got {text!r}") from None
    if not all(math.isfinite(v) for v in (vx, vy, vz)):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return (vx, vy, vz)


def turbulence_level(text: str) -> float:
    """LIGHT, MODERATE, SEVERE or W20 in m/s (>= 0): the Dryden intensity."""
    if text.upper() in TURBULENCE_LEVELS:
        return TURBULENCE_LEVELS[text.upper()]
    try:
        return non_negative(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(
            f"want {'|'.join(TURBULENCE_LEVELS)} or W20 in m/s (>= 0), got {text!r}"
        ) from None


def add_sim_parser(commands: Subcommands) -> None:
    sim = commands.add_parser(
        "sim",
        help="simulate the paper's nonlinear model: open loop (rotor speeds) or a closed-loop "
        "scenario with the C++ mixer",
        description="Open-loop or closed-loop simulation (docs/simulation.md): RK4, motors "
        f"with lag. Scenarios: {', '.join(SCENARIOS)}.",
    )
    sim.add_argument("airframe", metavar="AIRFRAME", help="airframe file")
    mode = sim.add_mutually_exclusive_group(required=True)
    mode.add_argument(
        "--open-loop",
        metavar="SPEEDS.csv",
        help="CSV: column t (s) and one column per rotor name (rad/s), held",
    )
    mode.add_argument("--scenario", metavar="NAME", help="closed loop: a scenario's name")
    sim.add_argument("--dt", type=positive, help="open loop: time step in s (0.001)")
    sim.add_argument("--duration", type=positive, help="open loop: s (to the last row)")
    sim.add_argument(
        "--attitude",
        choices=("quaternion", "euler"),
        help="open loop: attitude state (default quaternion: no gimbal lock)",
    )
    sim.add_argument(
        "--engine",
        choices=("python", "cpp"),
        help="open loop: python (the oracle, default) or the C++ plant (quaternion only)",
    )
    sim.add_argument(
        "--efficiency",
        type=fraction,
        default=None,
        help=f"motor and ESC efficiency for the energy (the airframe's, else {DEFAULT_EFFICIENCY})",
    )
    sim.add_argument("--output", metavar="TRAJ.csv", help="open loop: write the trajectory")
    _add_scenario_options(sim)
    add_monte_carlo_options(sim)
    sim.add_argument("--json", action="store_true", help="print JSON (stable keys)")
    add_body_argument(sim)
    sim.set_defaults(handler=run_sim)


def _add_scenario_options(sim: argparse.ArgumentParser) -> None:
    sim.add_argument("--algorithm", choices=ALGORITHMS, help="scenario: mixer (prioritized)")
    sim.add_argument("--failure-tables", action="store_true", default=None,
                     help="scenario, clip/px4/px4-ca: a stopped rotor switches the mixer to "
                     "its failure table (docs/mixer.md section 6)")  # fmt: skip
    sim.add_argument("--rate", type=rate, metavar="HZ", help="scenario: control rate (1000)")
    sim.add_argument("--plot", metavar="OUT.png", help="scenario: write a figure (PNG)")
    sim.add_argument(
        "--failed", type=rotors, metavar="ROTOR[,ROTOR...]",
        help="scenario: these rotors fail (names or 0-based indices), replacing the "
        "scenario's own failures",
    )  # fmt: skip
    sim.add_argument(
        "--fail-at", type=non_negative, metavar="SECONDS",
        help="scenario: when they fail (default: the scenario's failure time, else 1 s)",
    )  # fmt: skip
    sim.add_argument(
        "--failure", choices=FAILURE_KINDS,
        help="scenario: stop (default), stuck (command frozen) or partial",
    )  # fmt: skip
    sim.add_argument(
        "--remaining", type=fraction, metavar="SHARE",
        help="scenario, --failure partial: the share of thrust left (0.5)",
    )  # fmt: skip
    sim.add_argument(
        "--wind", type=wind_velocity, metavar="VX,VY,VZ",
        help="scenario: steady wind in m/s, earth frame (z up), replacing the scenario's",
    )  # fmt: skip
    sim.add_argument(
        "--turbulence", type=turbulence_level, metavar="LEVEL",
        help="scenario: Dryden turbulence LIGHT, MODERATE, SEVERE or W20 in m/s (0: none), "
        "replacing the scenario's",
    )  # fmt: skip


def scenario_wind(args: argparse.Namespace) -> Wind | None:
    """The scenario's wind changed by --wind and --turbulence; None: the scenario's own."""
    if args.wind is None and args.turbulence is None:
        return None
    base = SCENARIOS[args.scenario].wind if args.scenario in SCENARIOS else Wind()
    steady = base.steady if args.wind is None else args.wind
    turbulence = base.turbulence
    if args.turbulence is not None:
        seed = 0 if turbulence is None else turbulence.seed
        turbulence = Turbulence(args.turbulence, seed) if args.turbulence > 0.0 else None
    return Wind(steady, turbulence)


def scenario_failures(args: argparse.Namespace) -> tuple[MotorFailure, ...] | None:
    """The failures --failed, --fail-at, --failure and --remaining ask for; None: the
    scenario's own. ValueError for options that cannot be applied."""
    base = SCENARIOS[args.scenario].failures if args.scenario in SCENARIOS else ()
    if args.failed is None:
        options = given_options(args, ("fail_at", "failure", "remaining"))
        if not options:
            return None
        if not base:
            raise ValueError(f"{', '.join(options)}: scenario {args.scenario!r} fails no "
                             "rotor; name one with --failed")  # fmt: skip
        motors = [f.motor for f in base]
    else:
        chosen = scenario(args.scenario, args.airframe)
        names = load_airframe(chosen.airframe, args.body).rotor_names
        motors = rotor_indices(names, args.failed, chosen.airframe)
    kind = args.failure or "stop"
    if args.remaining is not None and kind != "partial":
        raise ValueError("--remaining: for --failure partial only")
    time = args.fail_at if args.fail_at is not None else (base[0].time if base else 1.0)
    remaining = 0.5 if args.remaining is None else args.remaining
    return tuple(MotorFailure(m, time, kind, remaining if kind == "partial" else 0.0)
                 for m in motors)  # fmt: skip


def run_sim(args: argparse.Namespace) -> int:
    if problem := misuse(args):  # the Monte-Carlo options
        return fail(problem)
    if args.scenario is not None:
        given = given_options(args, ("dt", "duration", "attitude", "engine", "output"))
        if given:
            return fail(f"{', '.join(given)}: for --open-loop only, not with --scenario")
        if args.monte_carlo is not None:
            return run_monte_carlo(args, lambda: chosen_scenario(args))
        return run_scenario(args)
    scenario_only = ("algorithm", "rate", "plot", "failed", "fail_at", "failure", "remaining",
                     "wind", "turbulence", "failure_tables")  # fmt: skip
    given = given_options(args, scenario_only)
    if given:
        return fail(f"{', '.join(given)}: for --scenario only, not with --open-loop")
    return run_open_loop_command(args)


def run_open_loop_command(args: argparse.Namespace) -> int:
    inputs = [args.airframe, args.open_loop, args.body]
    refuse_overwriting_inputs([args.output], inputs)  # main: exit 2
    airframe = load_airframe(args.airframe, args.body)
    dt = 0.001 if args.dt is None else args.dt
    attitude: Attitude = "quaternion" if args.attitude is None else args.attitude
    engine: Engine = "python" if args.engine is None else args.engine
    if engine == "cpp" and attitude != "quaternion":
        return fail("--engine cpp integrates a quaternion attitude: use --attitude quaternion")
    with run_errors(args.output) as outcome:  # SimInputError: a ValueError
        check_loop_flyable(airframe, dt)
        model = VehicleModel.from_airframe(airframe)
        motors = MotorModel.from_airframe(airframe)
        schedule = read_speed_schedule(args.open_loop, model.rotor_names)
        trajectory = run_open_loop(model, motors, schedule, dt, attitude, args.duration, engine)
        if args.output:
            write_trajectory_csv(args.output, airframe, trajectory)
    if outcome.failed is not None:
        return outcome.failed
    settings = {"dt": dt, "attitude": attitude, "engine": engine,
                "speeds_file": args.open_loop, "output": args.output}  # fmt: skip
    return print_report(args, sim_report(airframe, trajectory, settings, args.efficiency),
                        sim_text)  # fmt: skip


def chosen_scenario(args: argparse.Namespace) -> Scenario:
    """The scenario the options ask for; ValueError for options that cannot be applied."""
    failures = scenario_failures(args)
    chosen = scenario(args.scenario, args.airframe, args.algorithm, args.rate, failures,
                      scenario_wind(args))  # fmt: skip
    if args.body is not None:
        chosen = replace(chosen, body=args.body)
    if args.failure_tables:
        if chosen.algorithm == "prioritized":
            raise ValueError("--failure-tables: for --algorithm clip, px4 or px4-ca "
                             "(prioritized needs none)")  # fmt: skip
        chosen = replace(chosen, failure_tables=True)
    return chosen


def run_scenario(args: argparse.Namespace) -> int:
    """`sim AIRFRAME --scenario NAME`: fly it, print the metrics, plot when asked."""
    refuse_overwriting_inputs([args.plot], [args.airframe, args.body])  # main: exit 2
    # run_errors inside the bar's block: an error line is printed before the bar is cleared
    with terminal_progress(f"sim {args.scenario}", " s") as bar, run_errors(args.plot) as outcome:
        chosen = chosen_scenario(args)
        result = run_closed_loop(chosen, None if bar is None else _seconds(bar, chosen))
        if args.plot:
            plot_run(result, args.plot)
    if outcome.failed is not None:
        return outcome.failed
    return print_report(args, scenario_report(result, args.efficiency), scenario_text)


def _seconds(bar: Progress, chosen: Scenario) -> Callable[[float], None]:
    """The loop's progress (a fraction) as simulated seconds on the bar."""
    return lambda fraction: bar(round(fraction * chosen.duration, 3), chosen.duration)
