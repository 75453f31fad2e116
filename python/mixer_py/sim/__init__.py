"""Simulation of the paper's nonlinear multirotor model (eqs. 1-16), motors and energy.

Modules: `vehicle` (rigid body), `aerodynamics` (drag, inflow, lift, flapping), `wind`
(steady and Dryden), `motor` (command -> speed, lag), `integrate` (RK4), `plant` (the same
step in C++), `energy`, `battery` (sag, discharge), `open_loop` (speed tables), `rotation`; the
closed loop: `controller` (data), `control_law` (its cycle), `scenarios`, `loop`, `metrics`,
`flight_battery`, `plots`, `report`; Monte-Carlo runs: `variation` (what the controller does
not know: plant factors, sensor noise), `monte_carlo`, `monte_carlo_summary`. The commands
`sim` and `energy` are in mixer_py.cli.
Docs: docs/simulation.md; conventions: docs/conventions.md.
"""

from __future__ import annotations

from .aerodynamics import Aerodynamics, aerodynamic_wrench
from .energy import DEFAULT_EFFICIENCY, Battery, HoverPower, hover_power, run_energy
from .integrate import initial_state, rk4_step, step_commands
from .loop import ClosedLoopResult, ExitStatus, run_closed_loop
from .metrics import metrics, report
from .monte_carlo import BOUNDS, run_batch
from .motor import MotorModel, command_from_thrust, thrust_from_command
from .open_loop import SimInputError, SpeedSchedule, Trajectory, read_speed_schedule, run_open_loop
from .plant import CppPlant
from .scenarios import SCENARIOS, Scenario, scenario
from .variation import PlantVariation, SensorNoise
from .vehicle import (
    DEFAULT_ATTITUDE,
    Attitude,
    Disturbance,
    StateDerivative,
    VehicleModel,
    VehicleState,
    gyroscopic_torque,
    rigid_body_derivative,
)
from .wind import TURBULENCE_LEVELS, Turbulence, Wind, wind_series

__all__ = [
    "BOUNDS",
    "DEFAULT_ATTITUDE",
    "DEFAULT_EFFICIENCY",
    "SCENARIOS",
    "TURBULENCE_LEVELS",
    "Aerodynamics",
    "Attitude",
    "Battery",
    "ClosedLoopResult",
    "CppPlant",
    "Disturbance",
    "ExitStatus",
    "HoverPower",
    "MotorModel",
    "PlantVariation",
    "Scenario",
    "SensorNoise",
    "SimInputError",
    "SpeedSchedule",
    "StateDerivative",
    "Trajectory",
    "Turbulence",
    "VehicleModel",
    "VehicleState",
    "Wind",
    "aerodynamic_wrench",
    "command_from_thrust",
    "gyroscopic_torque",
    "hover_power",
    "initial_state",
    "metrics",
    "read_speed_schedule",
    "report",
    "rigid_body_derivative",
    "rk4_step",
    "run_batch",
    "run_closed_loop",
    "run_energy",
    "run_open_loop",
    "scenario",
    "step_commands",
    "thrust_from_command",
    "wind_series",
]
