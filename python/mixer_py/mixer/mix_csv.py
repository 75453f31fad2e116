"""`mixer-py mix`: a CSV of commands through the C++ mixer into a CSV of outputs."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..airframe import load_airframe
from ..common.csv_io import numeric_columns, read_rows, write_columns
from ..common.errors import AirframeError, did_you_mean
from ..tables import Frame, MixerTables, Normalization, failure_tables, mixer_tables
from .cpp_mixer import MixerSettings, mix_commands


def mix_csv(
    airframe_path: str | Path,
    input_csv: str | Path,
    output_csv: str | Path,
    settings: MixerSettings,
    frame: Frame | None = None,
    normalization: Normalization = "native",
    failed: Sequence[int] = (),
    with_failure_tables: bool = False,
) -> MixerTables:
    """`mixer-py mix`: input columns named after the table axes (missing ones are 0 but
    thrust, which is required); output columns: one per rotor, achieved_<axis>,
    sat_<axis>; failed: 0-based indices of rotors that output 0 (stopped); with failure
    tables, one failed rotor is mixed with its failure table (FailoverMixer). The output is
    written atomically."""
    airframe = load_airframe(airframe_path)
    tables = mixer_tables(airframe, frame=frame, normalization=normalization)
    failure = failure_tables(airframe, tables) if with_failure_tables else ()
    header, rows = read_rows(input_csv)
    unknown = [c for c in header if c not in tables.axes]
    if unknown:
        hint = did_you_mean(unknown[0], tables.axes)
        raise AirframeError(input_csv, f"unknown column{hint} (table axes: "
                            f"{', '.join(tables.axes)})", key=unknown[0])  # fmt: skip
    if "thrust" in tables.axes and "thrust" not in header:
        raise AirframeError(input_csv, "missing column", key="thrust")
    present = [a for a in tables.axes if a in header]
    commands = np.zeros((len(rows), len(tables.axes)))
    commands[:, [tables.axes.index(a) for a in present]] = numeric_columns(input_csv, rows, present)
    result = mix_commands(tables, commands, settings, stopped=failed, failure=failure)
    names = [*tables.rotor_names, *(f"achieved_{a}" for a in tables.axes),
             *(f"sat_{a}" for a in tables.axes)]  # fmt: skip
    write_columns(output_csv, names, [*result.outputs.T, *result.achieved.T, *result.saturation.T])
    return tables
