"""mixer_py: generalized control allocation for multirotors.

The data flow, in module order: airframe files (`airframe_file`, `px4_geometry`) ->
the allocation matrix (`allocation`) -> what it can do (`analysis`) -> the command line
(`cli`). Conventions: docs/conventions.md.
"""

from __future__ import annotations

from .airframe import WRENCH_AXES, Airframe, Body, Rotor
from .airframe_file import load_airframe
from .allocation import allocation_column, allocation_matrix
from .analysis import (
    HoverSolution,
    RankInfo,
    actuation_class,
    controllable_axes,
    controllable_directions,
    hover_solution,
    rank_info,
    thrust_to_weight,
)
from .errors import AirframeError
from .reference_mixer import ReferenceResult, reference_mix
from .rotor_geometry import rotor_axis, rotor_position
from .tables import MixerTables, mixer_tables

__version__ = "0.1.0"

__all__ = [
    "WRENCH_AXES",
    "Airframe",
    "AirframeError",
    "Body",
    "HoverSolution",
    "MixerTables",
    "RankInfo",
    "ReferenceResult",
    "Rotor",
    "__version__",
    "actuation_class",
    "allocation_column",
    "allocation_matrix",
    "controllable_axes",
    "controllable_directions",
    "hover_solution",
    "load_airframe",
    "mixer_tables",
    "rank_info",
    "reference_mix",
    "rotor_axis",
    "rotor_position",
    "thrust_to_weight",
]
