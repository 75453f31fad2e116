"""Mixing with the C++ mixer (mixer_py._core.Mixer) from tables, arrays and CSV files.

The algorithms and every output field are specified in docs/mixer.md; this module only
connects MixerTables, numpy and files to the compiled mixer.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from . import _core
from .airframe_file import load_airframe
from .csv_io import numeric_columns, read_rows, write_columns
from .errors import AirframeError
from .tables import Frame, MixerTables, Normalization, mixer_tables

ALGORITHMS = ("clip", "px4", "px4-ca")


@dataclass(frozen=True)
class MixerSettings:
    """docs/mixer.md sections 3-4: algorithm, MC_AIRMODE, yaw headroom, output stage."""

    algorithm: str = "px4"
    airmode: int = 0
    yaw_headroom: float = 0.15
    thrust_model_factor: float = 0.0
    idle: float = 0.0
    slew_rate: float = 0.0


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
    return mixer


def mix_commands(
    tables: MixerTables, commands: ArrayLike, settings: MixerSettings | None = None, dt: float = 0.0
) -> _core.MixBatch:
    """K commands (K x M, table axis order) through a fresh C++ mixer."""
    batch = np.atleast_2d(np.asarray(commands, dtype=np.float32))
    return cpp_mixer(tables, settings).mix_batch(batch, dt)


def mix_csv(
    airframe_path: str | Path,
    input_csv: str | Path,
    output_csv: str | Path,
    settings: MixerSettings,
    frame: Frame | None = None,
    normalization: Normalization = "native",
) -> MixerTables:
    """`mixer-py mix`: input columns named after the table axes (missing ones are 0 but
    thrust, which is required); output columns: one per rotor, achieved_<axis>,
    sat_<axis>. The output is written atomically."""
    tables = mixer_tables(load_airframe(airframe_path), frame=frame, normalization=normalization)
    header, rows = read_rows(input_csv)
    unknown = [c for c in header if c not in tables.axes]
    if unknown:
        raise AirframeError(
            input_csv, f"unknown column (table axes: {', '.join(tables.axes)})", key=unknown[0]
        )
    if "thrust" in tables.axes and "thrust" not in header:
        raise AirframeError(input_csv, "missing column", key="thrust")
    present = [a for a in tables.axes if a in header]
    commands = np.zeros((len(rows), len(tables.axes)))
    commands[:, [tables.axes.index(a) for a in present]] = numeric_columns(input_csv, rows, present)
    result = mix_commands(tables, commands, settings)
    names = [*tables.rotor_names, *(f"achieved_{a}" for a in tables.axes),
             *(f"sat_{a}" for a in tables.axes)]  # fmt: skip
    write_columns(output_csv, names, [*result.outputs.T, *result.achieved.T, *result.saturation.T])
    return tables
