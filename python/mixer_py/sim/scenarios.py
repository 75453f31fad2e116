"""Closed-loop scenarios as data: what to fly, for how long, and what goes wrong on the way.

A `Scenario` names an airframe file, the control rate, a schedule of setpoints (each held
from its time on), disturbance pulses, motor failures, a payload and the wind (steady plus
Dryden turbulence, wind.py); `SCENARIOS` is the registry by name (table and what each shows:
docs/simulation.md). Units: s, Hz, m, deg (scenario data only; the code works in rad), N
(earth frame), N*m (body frame), kg, m/s (wind, earth frame).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..airframe import Airframe, load_airframe
from .controller import Setpoint
from .wind import CALM, TURBULENCE_LEVELS, Turbulence, Wind

# The repository's airframes/ folder (the registry's defaults; any file can replace them).
AIRFRAME_DIR = Path(__file__).resolve().parents[3] / "airframes"
START = (0.0, 0.0, 10.0)  # m: every scenario starts hovering here, 10 m above the ground
Triple = tuple[float, float, float]


@dataclass(frozen=True)
class SetpointChange:
    """From `time` s on: position (m, earth), yaw (deg); attitude_deg (roll, pitch) flies
    an attitude instead of the horizontal position (altitude still held)."""

    time: float
    position: Triple = START
    yaw_deg: float = 0.0
    attitude_deg: tuple[float, float] | None = None

    def setpoint(self) -> Setpoint:
        """The controller's setpoint (rad)."""
        angles = self.attitude_deg
        attitude = None if angles is None else (math.radians(angles[0]), math.radians(angles[1]))
        return Setpoint(np.array(self.position), math.radians(self.yaw_deg), attitude=attitude)


@dataclass(frozen=True)
class DisturbancePulse:
    """A force (N, earth frame, eq. 10) and moment (N*m, body frame, eq. 15) held from
    `start` for `duration` s."""

    start: float
    duration: float
    force_world: Triple = (0.0, 0.0, 0.0)
    torque_body: Triple = (0.0, 0.0, 0.0)


FAILURE_KINDS = ("stop", "stuck", "partial")


@dataclass(frozen=True)
class MotorFailure:
    """Rotor `motor` (0-based, file order) fails at `time` s, as `kind` says:
    - "stop": its command becomes 0 (it spins down with its time constant) and the mixer
      marks it stopped (`set_stopped`), keeping the healthy table;
    - "stuck": its command stays at the value it had (the motor no longer follows);
    - "partial": it makes only `remaining` (in (0, 1)) of its thrust and drag torque at
      any speed (a damaged propeller: its column of Gamma_B scaled in the plant).
    Only a stop is told to the mixer: a stuck or weak motor is what failure detection
    would have to find, and the mixer flies on with the healthy limits."""

    motor: int
    time: float
    kind: str = "stop"
    remaining: float = 0.0

    def check(self, rotor_count: int, where: str) -> None:
        """ValueError naming `where` (the airframe file) unless this failure is usable."""
        if not 0 <= self.motor < rotor_count:
            raise ValueError(f"{where}: no rotor {self.motor} to fail (0-based)")
        if self.kind not in FAILURE_KINDS:
            raise ValueError(f"unknown failure kind {self.kind!r} (one of {FAILURE_KINDS})")
        if self.kind == "partial" and not 0.0 < self.remaining < 1.0:
            raise ValueError(f"a partial failure keeps a thrust share in (0, 1), got "
                             f"{self.remaining:g}")  # fmt: skip
        if not (math.isfinite(self.time) and self.time >= 0.0):
            raise ValueError(f"a failure time must be finite and >= 0 s, got {self.time:g}")


@dataclass(frozen=True)
class Scenario:
    """One closed-loop run. airframe: file path; duration in s; rate: control rate in Hz
    (250-1000); algorithm: mixer algorithm; payload: extra mass in kg at the centre of
    gravity, known to the controller; hold_from: start of the window (s) where the
    "held" metrics are judged; climb_speed: the controller's climb limit in m/s; wind: the
    air's velocity (steady and turbulent), which the aerodynamics of the airframe feel;
    failure_tables: a stopped rotor switches clip and px4 to its failure table
    (tables.failure_tables, mixer/failover.hpp) in the cycle it stops."""

    name: str
    description: str
    airframe: str
    duration: float
    setpoints: tuple[SetpointChange, ...] = (SetpointChange(0.0),)
    disturbances: tuple[DisturbancePulse, ...] = ()
    failures: tuple[MotorFailure, ...] = ()
    payload: float = 0.0
    rate: float = 1000.0
    algorithm: str = "prioritized"
    hold_from: float = 1.0
    climb_speed: float = 5.0
    wind: Wind = CALM
    failure_tables: bool = False
    body: str | None = None  # a body file (--body) for the airframe file

    def loaded_airframe(self) -> Airframe:
        """The airframe file with the payload added to the body's mass (inertia kept: a
        point mass at the centre of gravity). AirframeError or ValueError if unusable."""
        base = load_airframe(self.airframe, self.body)
        if base.body is None:
            raise ValueError(f"{base.source_file}: no body (mass and inertia): cannot fly; "
                             "give --body FILE")  # fmt: skip
        body = replace(base.body, mass=base.body.mass + self.payload)
        return replace(base, body=body)


def _airframe(name: str) -> str:
    return str(AIRFRAME_DIR / f"{name}.toml")


def _up(dz: float) -> Triple:
    return (START[0], START[1], START[2] + dz)


_ALL = (
    Scenario(
        "hover", "hold position and heading in a steady 0.58 N breeze", _airframe("fx6"), 8.0,
        disturbances=(DisturbancePulse(0.0, 8.0, (0.5, 0.3, 0.0)),), hold_from=6.0,
    ),
    Scenario(
        "roll_step", "a 15 deg roll step (attitude mode, altitude held)", _airframe("fx6"),
        2.5, (SetpointChange(0.0), SetpointChange(0.5, attitude_deg=(15.0, 0.0))),
    ),
    Scenario(
        "pitch_step", "a 15 deg pitch step (attitude mode, altitude held)", _airframe("fx6"),
        2.5, (SetpointChange(0.0), SetpointChange(0.5, attitude_deg=(0.0, 15.0))),
    ),
    Scenario(
        "yaw_saturation", "a 150 deg yaw step with a 1 m move and a 3 m climb, 0.8 kg "
        "payload, in turbulence (a 1 s roll and pitch moment): yaw saturates the mixer",
        _airframe("fx6"), 4.0,
        (SetpointChange(0.0), SetpointChange(0.5, (1.0, 0.0, 13.0), 150.0)),
        (DisturbancePulse(0.7, 1.0, torque_body=(0.4, 0.2, 0.0)),), payload=0.8,
        hold_from=3.5,
    ),
    Scenario(
        "climb", "a 20 m climb at up to 15 m/s: full thrust, then braking", _airframe("fx6"),
        7.0, (SetpointChange(0.0), SetpointChange(0.5, _up(20.0))), hold_from=6.0,
        climb_speed=15.0,
    ),
    Scenario(
        "gust", "a 0.3 s gust of 6 N sideways and 0.3 N m of roll", _airframe("fx6"), 4.0,
        disturbances=(DisturbancePulse(1.0, 0.3, (0.0, 6.0, 0.0), (0.3, 0.0, 0.0)),),
        hold_from=3.5,
    ),
    Scenario(
        "motor_stop", "rotor 0 stops at 1 s; the mixer keeps the healthy table",
        _airframe("fx6"), 5.0, failures=(MotorFailure(0, 1.0),), hold_from=4.0,
    ),
    Scenario(
        "sideways", "move 1 m to the left at level attitude (fully actuated frames)",
        _airframe("nfx6"), 8.0,
        (SetpointChange(0.0), SetpointChange(0.5, (START[0], START[1] + 1.0, START[2]))),
        hold_from=7.0,
    ),
    Scenario(
        "payload", "a 1.3 kg payload (hover at 87 % of the rotor speed) and a 2 m move",
        _airframe("fx6"), 5.0,
        (SetpointChange(0.0), SetpointChange(0.5, (START[0] + 2.0, START[1], START[2]))),
        payload=1.3, hold_from=4.0,
    ),
    Scenario(
        "turbulence", "hold position in a 5 m/s wind with light Dryden turbulence (seed 1)",
        _airframe("fx6"), 8.0, hold_from=3.0,
        wind=Wind((4.0, 3.0, 0.0), Turbulence(TURBULENCE_LEVELS["LIGHT"], seed=1)),
    ),
)  # fmt: skip
SCENARIOS: dict[str, Scenario] = {s.name: s for s in _ALL}


def scenario(
    name: str,
    airframe: str | Path | None = None,
    algorithm: str | None = None,
    rate: float | None = None,
    failures: tuple[MotorFailure, ...] | None = None,
    wind: Wind | None = None,
) -> Scenario:
    """The registered scenario `name`, on another airframe file, algorithm or rate (Hz),
    or with other motor failures or another wind (replacing the scenario's own).

    Raises ValueError naming an unknown scenario.
    """
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r} (known: {', '.join(SCENARIOS)})")
    chosen = SCENARIOS[name]
    if airframe is not None:
        chosen = replace(chosen, airframe=str(airframe))
    if algorithm is not None:
        chosen = replace(chosen, algorithm=algorithm)
    if failures is not None:
        chosen = replace(chosen, failures=failures)
    if wind is not None:
        chosen = replace(chosen, wind=wind)
    return chosen if rate is None else replace(chosen, rate=rate)
