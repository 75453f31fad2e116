"""What one closed-loop run's plant and sensors have that the controller does not know.

A `PlantVariation` scales the plant's mass, principal inertia and aerodynamic coefficients
(the controller keeps the airframe's nominal values, so the run measures robustness) and
adds `SensorNoise` to the state the controller sees. The Monte-Carlo runs draw them
(monte_carlo.py); bounds and reasons: docs/simulation.md ("Monte-Carlo runs").
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..airframe import Vector
from .vehicle import VehicleModel


@dataclass(frozen=True)
class SensorNoise:
    """Zero-mean Gaussian noise on what the controller sees, drawn afresh each control
    cycle from `seed`: standard deviations position (m, per axis), velocity (m/s), attitude
    (rad, per axis: each quaternion component gets attitude / 2, then the quaternion is
    normalized, a rotation of about `attitude` rad per axis) and rate (rad/s, body)."""

    position: float = 0.0
    velocity: float = 0.0
    attitude: float = 0.0
    rate: float = 0.0
    seed: int = 0

    def series(self, cycles: int) -> Vector:
        """cycles x 13: the noise added to the flat state (plant.STATE_LAYOUT's first 13)."""
        sigma = np.repeat([self.position, self.velocity, self.attitude / 2, self.rate],
                          [3, 3, 4, 3])  # fmt: skip
        drawn: Vector = np.random.default_rng(self.seed).standard_normal((cycles, 13)) * sigma
        return drawn


@dataclass(frozen=True)
class PlantVariation:
    """Factors on the plant's nominal data: mass; inertia (principal axes x, y, z:
    J' = S^1/2 J S^1/2 with S = diag(inertia), symmetric and positive definite like J);
    drag (parasitic c_Dx, c_Dy, c_Dz); rotor_aero (k_d, k_z, k_h, k_flap). noise: the
    sensors' (None: ideal sensors)."""

    mass: float = 1.0
    inertia: tuple[float, float, float] = (1.0, 1.0, 1.0)
    drag: float = 1.0
    rotor_aero: float = 1.0
    noise: SensorNoise | None = None

    def apply(self, model: VehicleModel) -> VehicleModel:
        """The varied plant model (ValueError unless every factor is finite and > 0)."""
        factors = np.array([self.mass, *self.inertia, self.drag, self.rotor_aero])
        if not (np.all(np.isfinite(factors)) and np.all(factors > 0.0)):
            raise ValueError(f"plant variation factors must be finite and > 0, got {self}")
        root = np.sqrt(np.array(self.inertia))
        inertia = model.inertia * np.outer(root, root)
        aero = model.aerodynamics
        if aero is not None:
            aero = replace(aero, parasitic_drag=aero.parasitic_drag * self.drag,
                           k_d=aero.k_d * self.rotor_aero, k_z=aero.k_z * self.rotor_aero,
                           k_h=aero.k_h * self.rotor_aero,
                           k_flap=aero.k_flap * self.rotor_aero)  # fmt: skip
        return replace(model, mass=model.mass * self.mass, inertia=inertia,
                       inertia_inv=np.asarray(np.linalg.inv(inertia), np.float64),
                       aerodynamics=aero)  # fmt: skip
