"""The native TOML airframe format (docs/airframe-format.md): body, propulsion defaults
and rotors in the paper's parameters (chi, l, gamma_x, gamma_y, z) or Cartesian form."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ..common.errors import AirframeError
from .battery import read_battery
from .coaxial import apply_coaxial_factors
from .fields import TableReader
from .model import STANDARD_GRAVITY, Airframe, Body, Rotor
from .rotor_geometry import axis_problem, rotor_axis, rotor_position
from .rotor_list import check_magnitudes, read_rotor_list

DEFAULT_AIR_DENSITY = 1.225  # kg/m^3, ISA sea level

# motor and ESC efficiency in (0, 1]; a missing one defaults so that the product is the
# 0.8 planning figure of sim/energy.py (ESC about 0.95, motor 0.8 / 0.95 = 0.842)
DEFAULT_ESC_EFFICIENCY = 0.95
DEFAULT_MOTOR_EFFICIENCY = 0.8 / DEFAULT_ESC_EFFICIENCY
FRACTION_KEYS = ("motor_efficiency", "esc_efficiency", "coaxial_thrust_factor")  # (0, 1]
DRIVE_KEYS = (*FRACTION_KEYS, "coaxial_power_factor")  # the last: > 0 (coaxial.py)
PAPER_FORM_KEYS = ("chi", "l", "gamma_x", "gamma_y", "z")
CARTESIAN_FORM_KEYS = ("position", "axis")
PROPULSION_NUMBERS = (
    "k_f", "k_tau", "C_T", "C_P", "air_density", "radius",
    "omega_min", "omega_max", "J_TP", "motor_time_constant",
    "k_d", "k_z", "k_h", "k_flap", *DRIVE_KEYS,
)  # fmt: skip
AERODYNAMIC_KEYS = ("k_d", "k_z", "k_h", "k_flap")  # rotorpy's, >= 0, default 0 (off)
DRAG_KEYS = ("c_Dx", "c_Dy", "c_Dz")  # [body]: parasitic drag, >= 0, default 0 (off)
EXCLUSIVE = {"k_f": "C_T", "C_T": "k_f", "k_tau": "C_P", "C_P": "k_tau"}
PROPULSION_KEYS = (*PROPULSION_NUMBERS, "reversible")
ROTOR_KEYS = ("name", "spin", *PAPER_FORM_KEYS, *CARTESIAN_FORM_KEYS, *PROPULSION_KEYS)
TOP_KEYS = ("name", "description", "source", "body", "propulsion", "battery", "rotors")
BODY_KEYS = ("mass", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", "gravity", *DRAG_KEYS)

# A propulsion value and the reader (section) it came from, for error messages.
Sourced = tuple[Any, TableReader]


def airframe_from_native(doc: dict[str, Any], path: str | Path) -> Airframe:
    top = TableReader(doc, str(path))
    name = top.string("name", Path(path).stem)
    description = top.string("description", "")
    source = top.string("source", "")
    body = read_body(TableReader(top.table("body"), str(path), "body"))
    propulsion = TableReader(top.table("propulsion", {}), str(path), "propulsion")
    defaults = read_propulsion(propulsion)
    propulsion.finish(known=PROPULSION_KEYS)
    battery = None
    if top.has("battery"):
        battery = read_battery(TableReader(top.table("battery"), str(path), "battery"))
    raw_rotors = top.value("rotors", None)
    top.finish(known=TOP_KEYS)
    check_degrees(raw_rotors, str(path))
    rotors = read_rotor_list(
        raw_rotors, str(path), lambda raw, index: read_rotor(raw, str(path), index, defaults)
    )
    rotors = apply_coaxial_factors(rotors)
    for index, rotor in enumerate(rotors, start=1):  # a power factor of 1e300 overflows
        if rotor.coaxial_lower:
            check_magnitudes(rotor, str(path), index)
    check_thrust_to_weight(rotors, body, str(path))
    return Airframe(
        name=name,
        rotors=rotors,
        body=body,
        description=description,
        source=source,
        source_file=str(path),
        source_format="native",
        battery=battery,
    )


def check_thrust_to_weight(rotors: tuple[Rotor, ...], body: Body, path: str) -> None:
    """The rotors' summed full thrust (N) over the weight must be a finite float: a mass of
    1e-320 kg is positive, yet thrust-to-weight would be inf."""
    tops = [max(abs(r.omega_min), r.omega_max) for r in rotors]  # squares checked finite
    total = sum(r.k_f * top * top for r, top in zip(rotors, tops, strict=True))
    if not math.isfinite(total):
        raise AirframeError(path, "the rotors' summed thrust overflows a float", key="rotors")
    if not math.isfinite(total / body.weight):
        raise AirframeError(path, f"thrust over weight overflows a float: the weight "
                            f"{body.weight:.3g} N is too small", key="body.mass")  # fmt: skip


def check_degrees(raw_rotors: Any, path: str) -> None:
    """A likely radians-for-degrees mix-up: two or more rotors in the paper's form, every
    |chi| <= 2 pi and not all zero (no real frame has all its arms within 6.3 degrees)."""
    rotors = raw_rotors if isinstance(raw_rotors, list) else []
    chis = [(i, r["chi"]) for i, r in enumerate(rotors, start=1)
            if isinstance(r, dict) and type(r.get("chi")) in (int, float)]  # fmt: skip
    if len(chis) < 2 or any(not abs(c) <= 2.0 * math.pi for _, c in chis):
        return
    nonzero = [(i, c) for i, c in chis if c != 0.0]
    if nonzero:
        index, _ = nonzero[0]
        name = rotors[index - 1].get("name")
        shown = ", ".join(f"{c:g}" for _, c in chis[:6]) + (", ..." if len(chis) > 6 else "")
        raise AirframeError(
            path,
            f"degrees expected; these look like radians (every |chi| <= 2*pi: {shown}): "
            "write chi, gamma_x and gamma_y in degrees",
            key="chi", rotor_index=index, rotor_name=name if isinstance(name, str) else None,
        )  # fmt: skip


def read_body(reader: TableReader) -> Body:
    mass = reader.number("mass", positive=True)
    diagonal = [reader.number(k, positive=True) for k in ("Ixx", "Iyy", "Izz")]
    ixy, ixz, iyz = (reader.number(k, 0.0) for k in ("Ixy", "Ixz", "Iyz"))
    gravity = reader.number("gravity", STANDARD_GRAVITY, positive=True)
    drag = [reader.number(k, 0.0, non_negative=True) for k in DRAG_KEYS]
    reader.finish(known=BODY_KEYS)
    inertia = np.array([[diagonal[0], ixy, ixz], [ixy, diagonal[1], iyz], [ixz, iyz, diagonal[2]]])
    if not math.isfinite(mass * gravity):
        raise reader.error("mass", f"the weight mass * gravity overflows a float ({mass:.3g} kg)")
    with np.errstate(all="ignore"):
        eigenvalues = np.linalg.eigvalsh(inertia)
    if not np.all(np.isfinite(eigenvalues)):
        raise reader.error("Ixx", "the inertia matrix overflows a float (entries too large)")
    if eigenvalues.min() <= 0.0:
        raise reader.error("Ixy", "the inertia matrix is not positive definite")
    return Body(mass=mass, inertia=inertia, gravity=gravity,
                c_Dx=drag[0], c_Dy=drag[1], c_Dz=drag[2])  # fmt: skip


def read_propulsion(
    reader: TableReader, inherited: dict[str, Sourced] | None = None
) -> dict[str, Sourced]:
    """Propulsion values set in this table, layered over the inherited defaults."""
    values = dict(inherited or {})
    for key in PROPULSION_NUMBERS:
        if not reader.has(key):
            continue
        if key in EXCLUSIVE and reader.has(EXCLUSIVE[key]):
            raise reader.error(key, f"give {key} or {EXCLUSIVE[key]}, not both")
        non_negative = key in ("J_TP", "motor_time_constant", *AERODYNAMIC_KEYS)
        positive = key in ("k_f", "C_T", "air_density", "radius", "omega_max", *DRIVE_KEYS)
        free_sign = key == "omega_min"
        values[key] = (
            reader.number(key, positive=positive, non_negative=non_negative and not free_sign),
            reader,
        )
        if key in FRACTION_KEYS and values[key][0] > 1.0:
            raise reader.error(key, f"must be in (0, 1], got {values[key][0]:g}")
        values.pop(EXCLUSIVE.get(key, ""), None)
    for key in ("k_tau", "C_P"):
        if key in values and values[key][0] < 0.0:
            raise values[key][1].error(key, f"must not be negative, got {values[key][0]:g}")
    if reader.has("reversible"):
        values["reversible"] = (reader.boolean("reversible"), reader)
    return values


def _propulsion_value(values: dict[str, Sourced], key: str, default: Any = None) -> Any:
    return values[key][0] if key in values else default


def resolve_propulsion(values: dict[str, Sourced], rotor: TableReader) -> dict[str, Any]:
    """k_f, k_tau (eqs. 18, 20 when given as coefficients) and the speed limits."""
    rho = _propulsion_value(values, "air_density", DEFAULT_AIR_DENSITY)
    out: dict[str, Any] = {}
    for factor, coefficient, power in (("k_f", "C_T", 4), ("k_tau", "C_P", 5)):
        if factor in values:
            out[factor] = values[factor][0]
        elif coefficient in values:
            radius = _propulsion_value(values, "radius")
            if radius is None:
                raise values[coefficient][1].error("radius", f"{coefficient} needs the radius")
            # eqs. 18/20 with A = pi r^2: k = C * rho * pi * r^4 (thrust), r^5 (torque)
            out[factor] = values[coefficient][0] * rho * math.pi * radius**power
        else:
            raise rotor.error(factor, f"missing required key (give {factor} or {coefficient})")
    reversible = bool(_propulsion_value(values, "reversible", False))
    if "omega_max" not in values:
        raise rotor.error("omega_max", "missing required key")
    omega_max = values["omega_max"][0]
    omega_min = _propulsion_value(values, "omega_min", -omega_max if reversible else 0.0)
    where = values["omega_min"][1] if "omega_min" in values else rotor
    if not reversible and omega_min < 0.0:
        raise where.error("omega_min", f"must not be negative unless reversible, got {omega_min}")
    if omega_min >= omega_max:
        raise where.error(
            "omega_min", f"must be below omega_max ({omega_min:g} >= {omega_max:g} rad/s)"
        )
    out.update(
        omega_min=omega_min,
        omega_max=omega_max,
        J_TP=_propulsion_value(values, "J_TP", 0.0),
        motor_time_constant=_propulsion_value(values, "motor_time_constant", 0.0),
        reversible=reversible,
        **{key: _propulsion_value(values, key, 0.0) for key in AERODYNAMIC_KEYS},
        radius=_propulsion_value(values, "radius"),
        coaxial_thrust_factor=_propulsion_value(values, "coaxial_thrust_factor", 1.0),
        coaxial_power_factor=_propulsion_value(values, "coaxial_power_factor", 1.0),
    )
    if "motor_efficiency" in values or "esc_efficiency" in values:
        out["efficiency"] = _propulsion_value(
            values, "motor_efficiency", DEFAULT_MOTOR_EFFICIENCY
        ) * _propulsion_value(values, "esc_efficiency", DEFAULT_ESC_EFFICIENCY)
    return out


def read_rotor(raw: dict[str, Any], path: str, index: int, defaults: dict[str, Sourced]) -> Rotor:
    reader = TableReader(raw, path, rotor_index=index)
    name = reader.string("name", f"rotor{index}")
    reader.rotor_name = name
    spin_text = reader.string("spin", choices=("CW", "CCW"))
    paper = [k for k in PAPER_FORM_KEYS if k in raw]
    cartesian = [k for k in CARTESIAN_FORM_KEYS if k in raw]
    if paper and cartesian:
        raise reader.error(
            cartesian[0],
            f"mixes the Cartesian form ({', '.join(cartesian)}) with the paper's "
            f"parameters ({', '.join(paper)}); use one form",
        )
    if cartesian:
        position = reader.vector3("position")
        axis = reader.vector3("axis", [0.0, 0.0, 1.0])
        problem = axis_problem(axis)
        if problem:
            raise reader.error("axis", problem)
        axis = axis / np.linalg.norm(axis)
    else:
        chi = math.radians(reader.number("chi"))
        arm = reader.number("l", non_negative=True)
        gamma_x = math.radians(reader.number("gamma_x", 0.0))
        gamma_y = math.radians(reader.number("gamma_y", 0.0))
        position = rotor_position(chi, arm, reader.number("z", 0.0))
        axis = rotor_axis(chi, gamma_x, gamma_y)
    values = read_propulsion(reader, defaults)
    reader.finish(also_allowed=("reversible",), known=ROTOR_KEYS)
    propulsion = resolve_propulsion(values, reader)
    return Rotor(
        name=name,
        position=position,
        axis=axis,
        spin=1 if spin_text == "CW" else -1,
        **propulsion,
    )
