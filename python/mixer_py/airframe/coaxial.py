"""Coaxial pairs: a rotor in the wake of another on the same axis line makes less thrust
and takes more power for it (docs/airframe-format.md, "Coaxial rotors").

Found by geometry: two rotors whose axes agree within COAXIAL_ANGLE_DEG and whose hubs lie
on one line along that axis within COAXIAL_OFFSET. The lower one (behind the other along
the thrust axis n, so in its downwash) gets k_f * coaxial_thrust_factor and
k_tau * coaxial_power_factor (its drag torque, hence its shaft power k_tau omega^3, at the
same speed); a rotor below several others is penalised once.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .model import Rotor

COAXIAL_OFFSET = 0.005  # m, largest distance of a hub from the other rotor's axis line
COAXIAL_ANGLE_DEG = 1.0  # deg, largest angle between the two axes


def coaxial_lower(rotors: tuple[Rotor, ...]) -> list[bool]:
    """Per rotor: does another rotor sit ahead of it on its axis line (it is in the wake)?
    All pairs at once (N x N arrays: a file holds at most 1,024 rotors)."""
    axes = np.array([r.axis for r in rotors])
    positions = np.array([r.position for r in rotors])
    parallel = axes @ axes.T >= math.cos(math.radians(COAXIAL_ANGLE_DEG))  # [i, j]
    offset = positions[None, :, :] - positions[:, None, :]  # j's hub seen from i's
    ahead = np.einsum("ijk,ik->ij", offset, axes)  # along i's axis
    across = np.linalg.norm(offset - ahead[:, :, None] * axes[:, None, :], axis=2)
    lower = parallel & (ahead > 0.0) & (across <= COAXIAL_OFFSET)
    return [bool(row.any()) for row in lower]


def apply_coaxial_factors(rotors: tuple[Rotor, ...]) -> tuple[Rotor, ...]:
    """The rotors with every lower rotor of a coaxial pair marked and its k_f, k_tau scaled
    by its coaxial factors (1 when the file gives none: no change)."""
    return tuple(
        replace(r, k_f=r.k_f * r.coaxial_thrust_factor, k_tau=r.k_tau * r.coaxial_power_factor,
                coaxial_lower=True) if lower else r
        for r, lower in zip(rotors, coaxial_lower(rotors), strict=True)
    )  # fmt: skip
