"""Mixing with the C++ mixer (mixer_py._core.Mixer) from tables and arrays.

The algorithms and every output field are specified in docs/mixer.md; this module only
connects MixerTables, numpy and files to the compiled mixer.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from ..tables import MixerTables

ALGORITHMS = ("clip", "px4", "px4-ca", "prioritized")
GROUP_ORDER = ("attitude", "thrust", "yaw", "force")  # prioritized's default (docs/prioritized.md)


@dataclass(frozen=True)
class MixerSettings:
    """docs/mixer.md sections 3-4: algorithm, MC_AIRMODE, yaw headroom, output stage;
    budget, yaw_reserve and order of the prioritized allocator (docs/prioritized.md)."""

    algorithm: str = "px4"
    airmode: int = 0
    yaw_headroom: float = 0.15
    thrust_model_factor: float = 0.0
    idle: float = 0.0
    slew_rate: float = 0.0
    budget: float = 1.0
    yaw_reserve: float = 0.0
    order: tuple[str, ...] = GROUP_ORDER


def cpp_mixer(tables: MixerTables, settings: MixerSettings | None = None) -> _core.Mixer:
    """A C++ mixer holding the tables (float32) and configured; state starts reset."""
    settings = settings or MixerSettings()
    if settings.algorithm not in ALGORITHMS:
        raise ValueError(f"unknown algorithm {settings.algorithm!r} (one of {ALGORITHMS})")
    mixer = _core.Mixer(
        list(tables.axes), tables.mix, tables.effectiveness, tables.output_min,
        tables.output_max, tables.scales,
    )  # fmt: skip
    mixer.algorithm = settings.algorithm
    mixer.airmode = settings.airmode
    mixer.yaw_headroom = settings.yaw_headroom
    mixer.thrust_model_factor = settings.thrust_model_factor
    mixer.idle = settings.idle
    mixer.slew_rate = settings.slew_rate
    mixer.budget = settings.budget
    mixer.yaw_reserve = settings.yaw_reserve
    mixer.order = list(settings.order)
    return mixer


def failover_mixer(
    tables: MixerTables, failure: Sequence[MixerTables], settings: MixerSettings | None = None
) -> _core.FailoverMixer:
    """A C++ FailoverMixer (mixer/failover.hpp): the healthy tables and failure[i], rotor i
    failed (tables.failure_tables), configured alike; each cycle mixes with the table the
    stopped mask selects (docs/mixer.md section 6)."""
    return _core.FailoverMixer(cpp_mixer(tables, settings),
                               [cpp_mixer(f, settings) for f in failure])  # fmt: skip


def mix_commands(
    tables: MixerTables, commands: ArrayLike, settings: MixerSettings | None = None,
    dt: float = 0.0, stopped: Sequence[int] = (), failure: Sequence[MixerTables] = (),
) -> _core.MixBatch:  # fmt: skip
    """K commands (K x M, table axis order) through a fresh C++ mixer; stopped: 0-based
    indices of rotors that output 0 (docs/mixer.md section 4); failure: the failure tables
    (one per rotor) for a FailoverMixer, or () for a plain Mixer."""
    batch = np.atleast_2d(np.asarray(commands, dtype=np.float32))
    mask = [i in stopped for i in range(len(tables.rotor_names))]
    if failure:
        failover = failover_mixer(tables, failure, settings)
        failover.set_stopped(mask)
        rows = [failover.mix_one(row, dt) for row in batch.astype(np.float64)]

        def stacked(name: str) -> Any:
            return np.array([getattr(r, name) for r in rows]).reshape(len(rows), -1)

        return _core.MixBatch(stacked("outputs"), stacked("thrust"), stacked("achieved"),
                              stacked("unallocated"), stacked("saturation"),
                              stacked("motor_limit"),
                              np.array([r.flags for r in rows], dtype=np.uint32))  # fmt: skip
    mixer = cpp_mixer(tables, settings)
    if stopped:
        mixer.set_stopped(mask)
    return mixer.mix_batch(batch, dt)
