"""The internal representation of an airframe: a rigid body and its rotors.

Every file format (the native TOML, PX4 geometry files) is turned into these types,
in the paper's body frame (x forward, y left, z up; see docs/conventions.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

Vector = NDArray[np.float64]

STANDARD_GRAVITY = 9.80665  # m/s^2
WRENCH_AXES = ("fx", "fy", "fz", "tau_x", "tau_y", "tau_z")
# PX4 files are front-right-down; this body frame is front-left-up (docs/conventions.md).
FRD_TO_FLU = np.diag([1.0, -1.0, -1.0])


@dataclass(frozen=True, eq=False)
class Body:
    """Rigid-body data (eq. 7-12).

    mass in kg; inertia a symmetric positive-definite 3x3 matrix in kg*m^2 about the
    centre of gravity, body axes; gravity in m/s^2 (magnitude, acting along -z_E);
    c_Dx, c_Dy, c_Dz: parasitic drag of the frame in N/(m/s)^2 along the body axes, acting
    at the centre of gravity (rotorpy's names; 0 = none; docs/simulation.md).
    """

    mass: float
    inertia: Vector
    gravity: float = STANDARD_GRAVITY
    c_Dx: float = 0.0
    c_Dy: float = 0.0
    c_Dz: float = 0.0

    @property
    def weight(self) -> float:
        """m*g in N."""
        return self.mass * self.gravity


@dataclass(frozen=True, eq=False)
class Rotor:
    """One propulsion unit, in the internal frame.

    position: xi_R in m (eq. 21, extended by a height z);
    axis: unit thrust direction n_R (eq. 22);
    spin: P_i at positive speed, +1 for CW and -1 for CCW seen from above (eq. 25);
    k_f in N/(rad/s)^2 (eq. 17), k_tau in N*m/(rad/s)^2 (eq. 19);
    omega_min, omega_max: limits of the signed speed in rad/s (a reversible rotor may
    have omega_min < 0); J_TP in kg*m^2 (eq. 14); motor_time_constant in s.
    Aerodynamics (rotorpy's names, in the rotor's own frame; 0 = none; docs/simulation.md):
    k_d rotor drag (H-force) and k_z induced inflow in N/((rad/s)(m/s)), k_h translational
    lift in N/(m/s)^2, k_flap flapping moment in N*m/((rad/s)(m/s)).
    radius: propeller radius in m (None: not given); efficiency: motor times ESC, in
    (0, 1] (None: not given, the 0.8 planning figure applies). coaxial_lower: the rotor
    sits in the wake of another on its axis line (airframe/coaxial.py), and its k_f and
    k_tau already carry coaxial_thrust_factor and coaxial_power_factor.
    """

    name: str
    position: Vector
    axis: Vector
    spin: Literal[1, -1]
    k_f: float
    k_tau: float
    omega_min: float
    omega_max: float
    J_TP: float
    motor_time_constant: float
    reversible: bool
    k_d: float = 0.0
    k_z: float = 0.0
    k_h: float = 0.0
    k_flap: float = 0.0
    radius: float | None = None
    efficiency: float | None = None
    coaxial_thrust_factor: float = 1.0
    coaxial_power_factor: float = 1.0
    coaxial_lower: bool = False

    @property
    def squared_speed_limits(self) -> tuple[float, float]:
        """Limits of the signed squared speed omega*|omega| in (rad/s)^2."""
        return (self.omega_min * abs(self.omega_min), self.omega_max**2)


@dataclass(frozen=True)
class BatteryPack:
    """A battery of `cells` equal cells in series (docs/airframe-format.md, [battery]).

    capacity_mah in mAh; internal_resistance in ohm per cell; usable_fraction of the
    capacity in (0, 1]; open_circuit_voltage: V per cell at evenly spaced states of charge
    from empty (0) to full (1), non-decreasing (sim/battery.py interpolates it).
    """

    cells: int
    capacity_mah: float
    internal_resistance: float
    usable_fraction: float
    open_circuit_voltage: tuple[float, ...]

    @property
    def resistance(self) -> float:
        """Pack resistance in ohm: the cells in series."""
        return self.cells * self.internal_resistance

    @property
    def full_voltage(self) -> float:
        """Open-circuit pack voltage when full, V (omega_max is taken a sag below it, at the
        hover load: sim/battery.py)."""
        return self.cells * self.open_circuit_voltage[-1]


@dataclass(frozen=True, eq=False)
class Airframe:
    """A multirotor: its rotors in file order and, when the file has one, its body.

    source_format is "native" or "px4-geometry"; a PX4 geometry file carries no body,
    and its k_f, k_tau are PX4's dimensionless Ct, Cm at omega_max = 1. battery: the
    file's [battery] (None: none given).
    """

    name: str
    rotors: tuple[Rotor, ...]
    body: Body | None
    description: str = ""
    source: str = ""
    source_file: str = ""
    source_format: str = "native"
    battery: BatteryPack | None = None
    body_file: str = ""  # the body file (--body) the body and propulsion came from, if any

    @property
    def source_label(self) -> str:
        """The file(s) an error of the whole airframe names: the source, with the body file."""
        return self.source_file + (f" with the body of {self.body_file}" if self.body_file else "")

    @property
    def rotor_count(self) -> int:
        return len(self.rotors)

    @property
    def rotor_names(self) -> list[str]:
        return [r.name for r in self.rotors]
