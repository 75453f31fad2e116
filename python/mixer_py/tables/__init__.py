"""Stage 3: mixer tables from the allocation matrix, and the files they are written to.

`model` (the MixerTables type, axes, frames) -> `axes` (which axes a table has) ->
`px4_normalization` and `build` (the normalizations, `mixer_tables`) -> the writers
`cpp_header`, `json_tables` -> `generate` (`mixer-py generate`, refusing what the C++
mixer cannot use: `cpp_limits`).
"""

from __future__ import annotations

from .build import mixer_tables
from .cpp_header import cpp_header, cpp_identifier
from .cpp_limits import CPP_MAX_ROTORS, check_cpp_usable
from .failure_tables import failure_tables
from .generate import FORMATS, Format, generate_file, render
from .json_tables import load_tables_json, tables_json
from .model import (
    AXIS_WRENCH,
    FRD_SIGN,
    NORMALIZATIONS,
    TABLE_AXES,
    Frame,
    MixerTables,
    Normalization,
)

__all__ = [
    "AXIS_WRENCH",
    "CPP_MAX_ROTORS",
    "FORMATS",
    "FRD_SIGN",
    "NORMALIZATIONS",
    "TABLE_AXES",
    "Format",
    "Frame",
    "MixerTables",
    "Normalization",
    "check_cpp_usable",
    "cpp_header",
    "cpp_identifier",
    "failure_tables",
    "generate_file",
    "load_tables_json",
    "mixer_tables",
    "render",
    "tables_json",
]
