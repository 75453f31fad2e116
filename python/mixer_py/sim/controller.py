"""A cascaded position -> attitude -> rate controller producing mixer commands.

Output: the normalized command of docs/mixer.md section 2, in the table's axis order
(roll, pitch, yaw[, fx, fy], thrust); one command unit is `tables.scales` N*m or N.
Flat (rank-4) frames tilt to push sideways; tables with fx and fy (fully actuated frames)
hold the attitude setpoint and push with the body force. Gains come from bandwidths:
the rate loop sits below the motor bandwidth (0.3 / tau), attitude and position loops a
factor 4 below each other, and the inertia turns the rate loop's angular acceleration into
torque. Frames and quaternion convention: docs/conventions.md (tables must be "flu").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..airframe import Airframe, Vector
from ..tables import MixerTables
from .rotation import cross, quaternion_from_euler, quaternion_product, rotation_from_quaternion
from .vehicle import VehicleState

DEFAULT_RATE_BANDWIDTH = 25.0  # rad/s, with instantaneous motors


@dataclass(frozen=True)
class ControllerGains:
    """Loop bandwidths in rad/s, damping ratio of the position loop, tilt limit in rad."""

    rate: float
    attitude: float
    position: float
    yaw_attitude: float
    damping: float = 1.0
    max_tilt: float = math.radians(35.0)

    @classmethod
    def from_airframe(cls, airframe: Airframe) -> ControllerGains:
        tau = max(r.motor_time_constant for r in airframe.rotors)
        rate = min(DEFAULT_RATE_BANDWIDTH, 0.3 / tau) if tau > 0.0 else DEFAULT_RATE_BANDWIDTH
        return cls(rate=rate, attitude=rate / 4, position=rate / 16, yaw_attitude=rate / 8)


def _zero3() -> Vector:
    return np.zeros(3)


@dataclass(frozen=True)
class Setpoint:
    """position in m and velocity (feed-forward) in m/s, earth frame; yaw in rad."""

    position: Vector = field(default_factory=_zero3)
    yaw: float = 0.0
    velocity: Vector = field(default_factory=_zero3)


@dataclass(frozen=True, eq=False)
class Controller:
    """Constant data: mass (kg), g (m/s^2), inertia (kg*m^2), tables (flu), gains."""

    mass: float
    gravity: float
    inertia: Vector
    tables: MixerTables
    gains: ControllerGains

    @classmethod
    def from_airframe(
        cls, airframe: Airframe, tables: MixerTables, gains: ControllerGains | None = None
    ) -> Controller:
        if airframe.body is None or tables.frame != "flu":
            raise ValueError(f"{airframe.source_file}: the controller needs a body and flu tables")
        gains = ControllerGains.from_airframe(airframe) if gains is None else gains
        body = airframe.body
        return cls(body.mass, body.gravity, np.array(body.inertia), tables, gains)

    @property
    def fully_actuated(self) -> bool:
        return "fx" in self.tables.axes and "fy" in self.tables.axes


def _tilted_attitude(force: Vector, yaw: float, max_tilt: float) -> Vector:
    """q_world_body whose z axis points along `force` (tilt-limited) at heading `yaw`."""
    z = force / np.linalg.norm(force)
    tilt = math.acos(max(-1.0, min(1.0, z[2])))
    if tilt > max_tilt:
        horizontal = z[:2] / np.linalg.norm(z[:2])
        z = np.array([*(math.sin(max_tilt) * horizontal), math.cos(max_tilt)])
    y = cross(z, np.array([math.cos(yaw), math.sin(yaw), 0.0]))
    y = y / np.linalg.norm(y)
    R = np.column_stack([cross(y, z), y, z])
    w = math.sqrt(max(0.0, 1.0 + np.trace(R))) / 2  # tilt < 90 deg: w > 0
    return np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w),
                     (R[1, 0] - R[0, 1]) / (4 * w)])  # fmt: skip


def control(controller: Controller, state: VehicleState, setpoint: Setpoint) -> Vector:
    """The normalized mixer command (table axis order, unclamped: the mixer clamps)."""
    c, g = controller, controller.gains
    kp, kd = g.position**2, 2.0 * g.damping * g.position
    acceleration = kp * (setpoint.position - state.position)
    acceleration += kd * (setpoint.velocity - state.velocity)
    force = c.mass * (acceleration + np.array([0.0, 0.0, c.gravity]))  # earth frame, N
    if force[2] <= 0.0:
        force[2] = 1e-3 * c.mass * c.gravity  # never command a dive through zero thrust
    q = (
        state.attitude
        if state.representation == "quaternion"
        else quaternion_from_euler(state.attitude)
    )
    if c.fully_actuated:
        q_set = quaternion_from_euler(np.array([0.0, 0.0, setpoint.yaw]))
    else:
        q_set = _tilted_attitude(force, setpoint.yaw, g.max_tilt)
    body_force = rotation_from_quaternion(q).T @ force
    error = quaternion_product(q * np.array([1.0, -1.0, -1.0, -1.0]), q_set)
    error = error if error[0] >= 0.0 else -error  # the short way round
    gain = np.array([g.attitude, g.attitude, g.yaw_attitude])
    rate_set = 2.0 * gain * error[1:]
    w = state.angular_velocity
    torque = c.inertia @ (g.rate * (rate_set - w)) + cross(w, c.inertia @ w)
    physical = {"roll": torque[0], "pitch": torque[1], "yaw": torque[2], "fx": body_force[0],
                "fy": body_force[1], "thrust": body_force[2]}  # fmt: skip
    return np.array([physical[a] for a in c.tables.axes]) / c.tables.scales
