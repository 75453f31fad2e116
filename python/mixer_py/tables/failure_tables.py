"""Failure tables (`mixer-py generate --failure-tables`, docs/mixer.md section 6): for each
single rotor failure, the pseudo-inverse of the other rotors with the healthy scales kept.

Table i keeps the healthy axes, effectiveness, limits and scales; its mix is
pinv(E_i) S^T diag(scales), E_i the airframe's Gamma_B diag(omega_max^2) with rotor i's
column zero: the minimum-norm outputs of the remaining rotors for each command unit, in
the healthy table's units, and exactly 0 for rotor i. This is how the healthy mix is made
(docs/normalization.md: pinv of the full six-row matrix, for every normalization), so a
command means the same wrench with or without the failure. Where the failure costs an
axis (a quad's yaw, a rank-6 frame's sixth direction) the column is the least-squares one.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..airframe import Airframe
from ..allocation import RANK_RTOL
from .axes import axis_selector
from .build import physical_effectiveness, tidy
from .model import MixerTables


def failure_tables(airframe: Airframe, tables: MixerTables) -> tuple[MixerTables, ...]:
    """One table per rotor, in rotor order: `tables` (the airframe's healthy tables, any
    normalization and frame) with that rotor failed. ValueError if they do not match."""
    if tuple(airframe.rotor_names) != tables.rotor_names:
        raise ValueError(f"{airframe.source_file or airframe.name}: the tables are not this "
                         "airframe's (rotor names differ)")  # fmt: skip
    e_full = physical_effectiveness(airframe)
    wrench_per_unit = axis_selector(tables.axes, tables.frame).T * tables.scales  # 6 x M
    result = []
    for rotor in range(airframe.rotor_count):
        reduced = e_full.copy()
        reduced[:, rotor] = 0.0
        mix = np.linalg.pinv(reduced, rtol=RANK_RTOL) @ wrench_per_unit
        mix[rotor] = 0.0  # pinv's rounding noise on a zero column
        result.append(replace(tables, mix=tidy(mix)))
    return tuple(result)
