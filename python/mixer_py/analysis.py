"""What an allocation matrix can and cannot do: rank, actuation class, controllable
wrench directions, the hover solution and the thrust-to-weight ratio (paper section 5).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog, lsq_linear

from .airframe import WRENCH_AXES, Airframe, Vector
from .allocation import allocation_matrix

RANK_RTOL = 1e-9  # singular values below RANK_RTOL * sigma_max count as zero
HOVER_RTOL = 1e-9  # hover wrench residual allowed, relative to the weight


@dataclass(frozen=True)
class RankInfo:
    rank: int
    singular_values: list[float]
    tolerance: float  # absolute threshold used, = RANK_RTOL * sigma_max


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


def rank_info(gamma: Vector, rtol: float = RANK_RTOL) -> RankInfo:
    """Numerical rank of Gamma_B: singular values above rtol * the largest."""
    sv = np.linalg.svd(gamma, compute_uv=False)
    tol = float(rtol * sv[0]) if sv.size else 0.0
    return RankInfo(int(np.sum(sv > tol)), [float(s) for s in sv], tol)


def actuation_class(rank: int) -> str:
    """'fully-actuated' when Gamma_B has full row rank 6, else 'underactuated'."""
    return "fully-actuated" if rank == 6 else "underactuated"


def controllable_directions(gamma: Vector, rtol: float = RANK_RTOL) -> Vector:
    """Orthonormal basis (rank x 6, one row per direction) of the attainable wrench space."""
    u, sv, _ = np.linalg.svd(gamma)
    rank = int(np.sum(sv > rtol * sv[0]))
    basis: Vector = u[:, :rank].T
    return basis


def controllable_axes(gamma: Vector, rtol: float = RANK_RTOL) -> list[str]:
    """Wrench axes (fx ... tau_z) that can be commanded alone, without moving the others."""
    basis = controllable_directions(gamma, rtol)
    projector = basis.T @ basis
    return [
        name
        for k, name in enumerate(WRENCH_AXES)
        if np.linalg.norm(projector[:, k] - np.eye(6)[:, k]) < 1e-6
    ]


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
        return HoverSolution(False, "no body in the file (mass unknown)", [], [], [])
    gamma = allocation_matrix(airframe)
    target = hover_wrench(airframe)
    lower, upper = squared_speed_bounds(airframe)
    u = np.linalg.pinv(gamma) @ target
    if np.any(u < lower) or np.any(u > upper):
        u = lsq_linear(gamma, target, bounds=(lower, upper), method="bvls", tol=1e-14).x
    residual = float(np.linalg.norm(gamma @ u - target))
    if residual > HOVER_RTOL * airframe.body.weight * max(1.0, n):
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
