"""The paper's nonlinear rigid-body model of a multirotor (eqs. 1-16).

Frames and signs: docs/conventions.md (body FLU, earth z-up, spin +1 = CW seen from above);
equations and choices: docs/simulation.md. The model's input is the rotor speeds; motor
commands become speeds in `motor.py`. Position and velocity are in the earth frame (eq. 10),
the body rate in the body frame (eq. 15). Disturbance: the force d_f in the EARTH frame, as
eq. 10 adds it (a tether), the moment d_tau in the BODY frame, as eq. 15 adds it, and the
wind velocity (earth frame) the aerodynamics (`aerodynamics.py`) see as airspeed v - wind.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from ..airframe import Airframe, Vector
from ..allocation import allocation_matrix
from ..common.errors import AirframeError
from .aerodynamics import Aerodynamics, aerodynamic_wrench
from .rotation import (
    cross,
    euler_rate_matrix,
    quaternion_rate,
    rotation_from_euler,
    rotation_from_quaternion,
)

# The default is the quaternion: a flip or a tumbling failed vehicle passes pitch +-90 deg,
# where the Euler rates of eq. 1 (Omega_B, 1/cos(pitch)) are singular; the quaternion is not.
Attitude = Literal["quaternion", "euler"]
DEFAULT_ATTITUDE: Attitude = "quaternion"


def _zero3() -> Vector:
    return np.zeros(3)


@dataclass(frozen=True)
class Disturbance:
    """force_world: d_f in N, earth frame (eq. 10); torque_body: d_tau in N*m, body (eq. 15);
    wind_world: the air's velocity in m/s, earth frame (airspeed = xi_dot - wind)."""

    force_world: Vector = field(default_factory=_zero3)
    torque_body: Vector = field(default_factory=_zero3)
    wind_world: Vector = field(default_factory=_zero3)


NO_DISTURBANCE = Disturbance()


@dataclass(frozen=True, eq=False)
class VehicleModel:
    """Constant data of the model (N rotors); the state lives in `VehicleState`.

    mass in kg; gravity g in m/s^2 (gravity force [0, 0, -m g] in the earth frame);
    inertia, inertia_inv: 3x3, kg*m^2 and its inverse (full tensor, eq. 11);
    B_wrench_u: Gamma_B, 6xN, wrench per signed squared speed (eq. 16, 28);
    rotor_momentum_axes: 3xN, J_TP_i P_i n_i in kg*m^2 (eq. 14; see gyroscopic_torque);
    aerodynamics: drag, rotor drag, inflow, lift, flapping (aerodynamics.py); None = none.
    """

    mass: float
    gravity: float
    inertia: Vector
    inertia_inv: Vector
    B_wrench_u: Vector
    rotor_momentum_axes: Vector
    rotor_names: tuple[str, ...]
    aerodynamics: Aerodynamics | None = None

    @classmethod
    def from_airframe(cls, airframe: Airframe, gravity: float | None = None) -> VehicleModel:
        """The model of an airframe; `gravity` overrides the body's g (0 for no gravity)."""
        body = airframe.body
        if body is None:
            raise AirframeError(airframe.source_file, "no body (mass and inertia): cannot fly; "
                                "give --body FILE")  # fmt: skip
        axes = np.array([r.J_TP * r.spin * r.axis for r in airframe.rotors]).T
        return cls(
            mass=body.mass,
            gravity=body.gravity if gravity is None else gravity,
            inertia=np.array(body.inertia, dtype=np.float64),
            inertia_inv=np.asarray(np.linalg.inv(body.inertia), dtype=np.float64),
            B_wrench_u=allocation_matrix(airframe),
            rotor_momentum_axes=axes.reshape(3, airframe.rotor_count),
            rotor_names=tuple(airframe.rotor_names),
            aerodynamics=Aerodynamics.from_airframe(airframe),
        )

    @property
    def rotor_count(self) -> int:
        return len(self.rotor_names)


@dataclass(frozen=True)
class VehicleState:
    """The state at time t (s).

    position, velocity: xi and xi_dot in m, m/s, earth frame; attitude: q_world_body
    [w, x, y, z] (quaternion) or [roll, pitch, yaw] in rad (euler); angular_velocity:
    omega_B = [p, q, r] in rad/s, body frame; rotor_speed: signed omega_i in rad/s (N).
    """

    position: Vector
    velocity: Vector
    attitude: Vector
    angular_velocity: Vector
    rotor_speed: Vector
    representation: Attitude = DEFAULT_ATTITUDE
    time: float = 0.0

    @property
    def R_world_body(self) -> Vector:
        return attitude_matrix(self.attitude, self.representation)

    @property
    def body_velocity(self) -> Vector:
        """v^B = R^T xi_dot in m/s (eq. 1)."""
        v: Vector = self.R_world_body.T @ self.velocity
        return v


@dataclass(frozen=True)
class StateDerivative:
    """Time derivative of the rigid-body part of a state (SI units per second)."""

    position: Vector
    velocity: Vector
    attitude: Vector
    angular_velocity: Vector


def attitude_matrix(attitude: Vector, representation: Attitude) -> Vector:
    """R_world_body of a quaternion or of Euler angles (eq. 2)."""
    if representation == "quaternion":
        return rotation_from_quaternion(attitude)
    return rotation_from_euler(attitude)


def gyroscopic_torque(model: VehicleModel, omega_body: Vector, rotor_speed: Vector) -> Vector:
    """o_B in N*m, body frame (eq. 14 with each rotor's own axis n_i).

    A rotor with spin P_i (+1 = CW seen from above) at signed speed omega_i spins about
    -P_i n_i: its drag reaction on the body is +P_i k_tau n_i (eq. 24), so its angular
    momentum is h_i = -J_TP_i P_i omega_i n_i, and o_B = -omega_B x sum h_i
    = +sum_i J_TP_i (omega_B x n_i) P_i omega_i. Eq. 14 prints the opposite sign, which
    contradicts eq. 24 and breaks conservation of angular momentum (docs/simulation.md).
    """
    torque: Vector = cross(omega_body, model.rotor_momentum_axes @ rotor_speed)
    return torque


def reaction_torque(model: VehicleModel, rotor_acceleration: Vector) -> Vector:
    """The body's reaction to the motors spinning their rotors up or down, N*m, body frame.

    With h_i = -J_TP_i P_i omega_i n_i (gyroscopic_torque), the motor torque that changes
    h_i pushes back on the body: -dh_i/dt = +J_TP_i P_i omega_i_dot n_i. Speeding up a CW
    rotor (P = +1) turns the body the way its drag reaction does (+n, eq. 24). Not in the
    paper; total angular momentum is conserved only with it (docs/simulation.md).
    """
    torque: Vector = model.rotor_momentum_axes @ rotor_acceleration
    return torque


def rigid_body_derivative(
    model: VehicleModel,
    state: VehicleState,
    disturbance: Disturbance = NO_DISTURBANCE,
    rotor_acceleration: Vector | None = None,
) -> StateDerivative:
    """Eqs. 1, 10 and 15 at the state's own rotor speeds; `rotor_acceleration` (rad/s^2,
    N) adds the reaction torque of rotors changing speed; the aerodynamic wrench (if the
    model has one) at the airspeed R^T (xi_dot - wind)."""
    R = state.R_world_body
    w = state.angular_velocity
    speed = state.rotor_speed
    wrench = model.B_wrench_u @ (speed * np.abs(speed))  # eq. 16, signed squares
    if model.aerodynamics is not None:
        airspeed = R.T @ (state.velocity - disturbance.wind_world)
        wrench = wrench + aerodynamic_wrench(model.aerodynamics, airspeed, w, speed)
    gravity = np.array([0.0, 0.0, -model.mass * model.gravity])  # z up (seed NOTES 3)
    acceleration = (gravity + disturbance.force_world + R @ wrench[:3]) / model.mass  # eq. 10
    moment = (
        -cross(w, model.inertia @ w)
        + gyroscopic_torque(model, w, speed)
        + disturbance.torque_body
        + wrench[3:]
    )
    if rotor_acceleration is not None:
        moment = moment + reaction_torque(model, rotor_acceleration)
    if state.representation == "quaternion":
        attitude_rate = quaternion_rate(state.attitude, w)
    else:
        attitude_rate = euler_rate_matrix(state.attitude) @ w  # eq. 1
    return StateDerivative(state.velocity, acceleration, attitude_rate, model.inertia_inv @ moment)
