"""Motors: from a motor command y to a rotor speed, with first-order lag.

Thrust model (docs/mixer.md section 4): a command y in [0, 1] ([-1, 1] reversible) gives
the normalized thrust t = f y^2 + (1 - f) y (odd-symmetric, t(-y) = -t(y)), and t is
(omega / omega_max)^2 signed (eq. 17 at full speed), so the commanded speed is
omega_cmd = sign(t) omega_max sqrt(|t|), clamped to [omega_min, omega_max].
Lag: omega_dot = (omega_cmd - omega) / tau. The command is held over a step, so the speed
is integrated exactly, omega(s) = omega_cmd + (omega_0 - omega_cmd) exp(-s / tau): stable
for any step and any tau, and tau = 0 means the speed follows the command at once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..airframe import Airframe, Vector


@dataclass(frozen=True, eq=False)
class MotorModel:
    """Per-rotor motor data, N rotors in file order.

    omega_min, omega_max: signed speed limits in rad/s; time_constant: tau in s (0 = none);
    reversible: rotors that accept negative commands; thrust_model_factor: f in [0, 1];
    speed_scale: the reachable share of omega_max, in [0, 1] (battery sag, sim/battery.py):
    a command y gives speed_scale * omega_max * sqrt(t).
    """

    omega_min: Vector
    omega_max: Vector
    time_constant: Vector
    reversible: NDArray[np.bool_]
    thrust_model_factor: float = 0.0
    speed_scale: float = 1.0

    @classmethod
    def from_airframe(cls, airframe: Airframe, thrust_model_factor: float = 0.0) -> MotorModel:
        if not 0.0 <= thrust_model_factor <= 1.0:
            raise ValueError(f"thrust_model_factor must be in [0, 1], got {thrust_model_factor}")
        rotors = airframe.rotors
        return cls(
            omega_min=np.array([r.omega_min for r in rotors]),
            omega_max=np.array([r.omega_max for r in rotors]),
            time_constant=np.array([r.motor_time_constant for r in rotors]),
            reversible=np.array([r.reversible for r in rotors]),
            thrust_model_factor=thrust_model_factor,
        )

    def clamp_speed(self, omega: Vector) -> Vector:
        """Speeds in rad/s clamped into [omega_min, omega_max]."""
        clamped: Vector = np.clip(omega, self.omega_min, self.omega_max)
        return clamped

    def speed_from_command(self, command: Vector) -> Vector:
        """Commanded speed omega_cmd in rad/s of motor commands y (clamped to their range)."""
        y = np.clip(command, np.where(self.reversible, -1.0, 0.0), 1.0)
        t = thrust_from_command(y, self.thrust_model_factor)
        top = self.speed_scale * self.omega_max
        return self.clamp_speed(np.sign(t) * top * np.sqrt(np.abs(t)))

    def command_from_speed(self, omega: Vector) -> Vector:
        """The motor command y whose steady-state speed is omega (rad/s), the inverse."""
        omega = self.clamp_speed(omega)
        t = np.sign(omega) * (omega / self.omega_max) ** 2
        return command_from_thrust(t, self.thrust_model_factor)

    def speed_after(self, omega_0: Vector, omega_cmd: Vector, elapsed: float) -> Vector:
        """Rotor speed (rad/s) `elapsed` s after omega_0 under a held command omega_cmd."""
        start, target = self.clamp_speed(omega_0), self.clamp_speed(omega_cmd)
        tau = self.time_constant
        decay = np.where(tau > 0.0, np.exp(-elapsed / np.where(tau > 0.0, tau, 1.0)), 0.0)
        result: Vector = target + (start - target) * decay
        return result

    def acceleration(self, omega: Vector, omega_cmd: Vector) -> Vector:
        """d(omega)/dt in rad/s^2 of the first-order lag at speed omega under a held
        command: (omega_cmd - omega) / tau; 0 for an instantaneous motor (tau = 0), whose
        step change would be an impulse."""
        tau = self.time_constant
        target = self.clamp_speed(omega_cmd)
        rate: Vector = np.where(tau > 0.0, (target - omega) / np.where(tau > 0.0, tau, 1.0), 0.0)
        return rate

    def stage_speeds(self, omega_0: Vector, omega_cmd: Vector, dt: float) -> Vector:
        """Speeds (3 x N, rad/s) at the RK4 stage times 0, dt/2 and dt of one step."""
        return np.array([self.speed_after(omega_0, omega_cmd, s) for s in (0.0, dt / 2, dt)])


def thrust_from_command(command: Vector, f: float) -> Vector:
    """Normalized thrust t = f y^2 + (1 - f) y, odd-symmetric (docs/mixer.md 4.1)."""
    t: Vector = command * (f * np.abs(command) + (1.0 - f))
    return t


def command_from_thrust(thrust: Vector, f: float) -> Vector:
    """Motor command y of a normalized thrust t: the inverse of thrust_from_command.

    Written 2 t / ((1 - f) + sqrt((1 - f)^2 + 4 f |t|)), free of cancellation at small f.
    """
    linear = 1.0 - f
    denominator = linear + np.sqrt(linear * linear + 4.0 * f * np.abs(thrust))
    safe = np.where(denominator > 0.0, denominator, 1.0)
    y: Vector = np.where(denominator > 0.0, 2.0 * thrust / safe, 0.0)
    return y
