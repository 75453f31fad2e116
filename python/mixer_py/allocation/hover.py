"""Hovering (paper section 5): the rotor speeds that hold the weight at level attitude,
and the thrust-to-weight ratio, both within the rotors' speed limits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog, lsq_linear

from ..airframe import Airframe, Vector
from .matrix import allocation_matrix

HOVER_RTOL = 1e-9  # hover wrench residual allowed, relative to the weight


@dataclass(frozen=True)
class HoverSolution:
    """Rotor speeds that hold the weight at level attitude, or why there are none.

    squared_speeds: signed omega*|omega| in (rad/s)^2; omega in rad/s; throttle = omega/omega_max.
    """

    feasible: bool
    reason: str
    squared_speeds: list[float]
    omega: list[float]
    throttle: list[float]


def squared_speed_bounds(airframe: Airframe) -> tuple[Vector, Vector]:
    limits = np.array([r.squared_speed_limits for r in airframe.rotors])
    return limits[:, 0], limits[:, 1]


def hover_wrench(airframe: Airframe) -> Vector:
    """[0, 0, m g, 0, 0, 0]: the propulsion wrench that cancels gravity at level attitude."""
    if airframe.body is None:
        raise ValueError(f"{airframe.source_file}: the airframe has no body, so no weight")
    return np.array([0.0, 0.0, airframe.body.weight, 0.0, 0.0, 0.0])


def hover_solution(airframe: Airframe) -> HoverSolution:
    """Squared speeds u with Gamma_B u = hover wrench and u inside the speed limits.

    The minimum-norm solution is taken when it is inside the limits (it spreads the load
    evenly); otherwise bounded least squares looks for any solution inside them.
    """
    n = airframe.rotor_count
    if airframe.body is None:
        reason = "no body in the file (mass unknown; give --body FILE)"
        return HoverSolution(False, reason, [], [], [])
    gamma = allocation_matrix(airframe)
    target = hover_wrench(airframe)
    lower, upper = squared_speed_bounds(airframe)
    # A weight far beyond the rotors (a mass of 1e154 kg) overflows the squares inside the
    # solver and the residual: that is "not feasible", not a warning.
    with np.errstate(over="ignore", invalid="ignore"):
        u = np.linalg.pinv(gamma) @ target
        if np.any(u < lower) or np.any(u > upper):
            u = lsq_linear(gamma, target, bounds=(lower, upper), method="bvls", tol=1e-14).x
        residual = float(np.linalg.norm(gamma @ u - target))
    if not residual <= HOVER_RTOL * airframe.body.weight * max(1.0, n):
        reason = (
            "not feasible: the weight cannot be balanced at level attitude within the "
            f"speed limits (wrench residual {residual:.3g})"
        )
        return HoverSolution(False, reason, [], [], [])
    omega = np.sign(u) * np.sqrt(np.abs(u))
    omega_max = np.array([r.omega_max for r in airframe.rotors])
    return HoverSolution(
        True, "", [float(x) for x in u], [float(x) for x in omega],
        [float(x) for x in omega / omega_max],
    )  # fmt: skip


def thrust_to_weight(airframe: Airframe) -> float | None:
    """Largest upward force with zero net moment and zero side force, over m g.

    A linear programme over the squared speeds; for a symmetric flat frame it is the sum
    of the rotors' full thrust over the weight, for an asymmetric or tilted one less.
    """
    if airframe.body is None:
        return None
    gamma = allocation_matrix(airframe)
    lower, upper = squared_speed_bounds(airframe)
    others = np.delete(gamma, 2, axis=0)
    result = linprog(
        -gamma[2], A_eq=others, b_eq=np.zeros(5), bounds=list(zip(lower, upper, strict=True)),
        method="highs",
    )  # fmt: skip
    if not result.success:
        return 0.0
    return float(-result.fun / airframe.body.weight)
