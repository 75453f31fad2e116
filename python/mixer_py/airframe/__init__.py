"""Stage 1: airframe files in, the internal representation out.

`model` (Airframe, Body, Rotor) <- `rotor_geometry` (eqs. 21-27: a rotor's position and
axis from the paper's parameters) <- the readers `native`, `px4_geometry`, `px4_params`
(each with `fields` and `rotor_list`) <- `body_file` (`--body`: a body file's tables, read
by `native`'s code) <- `load` (`load_airframe`, every format, with or without a body file).
"""

from __future__ import annotations

from .load import load_airframe
from .model import STANDARD_GRAVITY, WRENCH_AXES, Airframe, Body, Rotor, Vector
from .rotor_geometry import rotor_axis, rotor_position

__all__ = [
    "STANDARD_GRAVITY",
    "WRENCH_AXES",
    "Airframe",
    "Body",
    "Rotor",
    "Vector",
    "load_airframe",
    "rotor_axis",
    "rotor_position",
]
