"""Body files (`--body FILE`): the [body], [propulsion] and [battery] tables of the native
format (docs/airframe-format.md) and nothing else, read by the native reader's own code.

A PX4 geometry or parameter file has no mass and only PX4's normalised Ct, Cm: with a body
file it becomes a native airframe with the PX4 file's rotor positions, axes, spins and
reversibility and the body file's body and propulsion. With a native airframe, the body
file's [body] (and [battery]) replace the airframe's and its [propulsion] keys override
the airframe's [propulsion] defaults; a key set in a rotor still wins (the native rule).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from ..common.errors import AirframeError, did_you_mean
from .battery import read_battery
from .fields import TableReader
from .model import Airframe
from .native import EXCLUSIVE, PROPULSION_KEYS, airframe_from_native, read_body, read_propulsion

BODY_FILE_KEYS = ("body", "propulsion", "battery")
# What a PX4 file lacks: one of each pair, and the top speed (PX4's is 1, normalised).
PHYSICAL_PROPULSION = (("k_f", "C_T"), ("k_tau", "C_P"), ("omega_max",))


def check_body_file(doc: dict[str, Any], path: str | Path) -> None:
    """Every table of a body file read as the native reader reads it: an AirframeError
    naming the body file for a missing, unknown or bad key."""
    unknown = sorted(k for k in doc if k not in BODY_FILE_KEYS)
    if unknown:  # first: `mass = 1` outside [body] is named as such, not as a missing [body]
        raise AirframeError(path, f"unknown key{did_you_mean(unknown[0], BODY_FILE_KEYS)}: a "
                            "body file holds [body], [propulsion] and [battery] only",
                            key=unknown[0])  # fmt: skip
    top = TableReader(doc, str(path))
    read_body(TableReader(top.table("body"), str(path), "body"))
    propulsion = TableReader(top.table("propulsion", {}), str(path), "propulsion")
    read_propulsion(propulsion)
    propulsion.finish(known=PROPULSION_KEYS)
    if top.has("battery"):
        read_battery(TableReader(top.table("battery"), str(path), "battery"))


def with_native_body(doc: dict[str, Any], body: dict[str, Any]) -> dict[str, Any]:
    """A native document with the body file's tables in (see the module text)."""
    merged = dict(doc)
    merged["body"] = body["body"]
    given = body.get("propulsion", {})
    defaults = {k: v for k, v in dict(doc.get("propulsion", {})).items()
                if k not in given and EXCLUSIVE.get(k) not in given}  # fmt: skip
    merged["propulsion"] = {**defaults, **given}
    if "battery" in body:
        merged["battery"] = body["battery"]
    return merged


def px4_as_native(
    airframe: Airframe, body: dict[str, Any], body_path: str | Path
) -> dict[str, Any]:
    """The native document of a PX4 airframe and a body file. PX4's Ct and Cm are
    normalised figures the body file's k_f and k_tau replace, so they must be the same for
    every rotor (one [propulsion] for all); omega_max must come from the body file."""
    given = body.get("propulsion", {})
    for keys in PHYSICAL_PROPULSION:
        if not any(k in given for k in keys):
            raise AirframeError(body_path, f"missing required key: {airframe.source_file} is "
                                f"a PX4 file, with no physical propulsion: give "
                                f"{' or '.join(keys)}", key=f"propulsion.{keys[0]}")  # fmt: skip
    first = airframe.rotors[0]
    for index, rotor in enumerate(airframe.rotors, start=1):
        if not (math.isclose(rotor.k_f, first.k_f) and math.isclose(rotor.k_tau, first.k_tau)):
            raise AirframeError(airframe.source_file, "PX4's Ct and Cm differ between rotors: "
                                "a body file gives one propulsion for all; write a native "
                                "airframe", rotor_index=index, rotor_name=rotor.name,
                                key="Ct")  # fmt: skip
    rotors = [{"name": r.name, "position": r.position.tolist(), "axis": r.axis.tolist(),
               "spin": "CW" if r.spin == 1 else "CCW", "reversible": r.reversible}
              for r in airframe.rotors]  # fmt: skip
    doc = {"name": airframe.name, "description": airframe.description,
           "source": airframe.source, "rotors": rotors}  # fmt: skip
    return {**doc, **body}


def apply_body_file(airframe_path: str | Path, body_path: str | Path,
                    doc: dict[str, Any]) -> Airframe:  # fmt: skip
    """Read the combined document; an error of the combination (say the body file's mass
    against the airframe's rotors) names both files."""
    try:
        combined = airframe_from_native(doc, airframe_path)
    except AirframeError as exc:
        raise AirframeError(f"{airframe_path} with the body of {body_path}", exc.reason,
                            key=exc.key, rotor_index=exc.rotor_index,
                            rotor_name=exc.rotor_name) from None  # fmt: skip
    return combined


def native_with_body(
    path: str | Path, doc: dict[str, Any], body: dict[str, Any], body_path: str | Path
) -> Airframe:
    """A native airframe document, its body replaced by the body file's."""
    combined = apply_body_file(path, body_path, with_native_body(doc, body))
    return replace(combined, body_file=str(body_path))


def px4_with_body(airframe: Airframe, body: dict[str, Any], body_path: str | Path) -> Airframe:
    """A PX4 airframe with the body file's body and propulsion."""
    doc = px4_as_native(airframe, body, body_path)
    combined = apply_body_file(airframe.source_file, body_path, doc)
    return replace(combined, source_format=airframe.source_format, body_file=str(body_path))
