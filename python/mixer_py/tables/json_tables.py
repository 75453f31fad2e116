"""The JSON form of a table set, and its loader (an exact round trip: floats are written
with Python's shortest repr, which reads back to the same float64).

Keys: docs/cli.md ("The JSON tables"); the meaning of each field: docs/mixer.md
section 1.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ..common.inputs import TEXT_LIMIT, read_input_text
from .model import MixerTables

FORMAT = "mixer_py tables"
SCALE_UNITS = {"roll": "N*m", "pitch": "N*m", "yaw": "N*m", "fx": "N", "fy": "N", "thrust": "N"}
MATRIX_KEYS = ("mix", "effectiveness")


def tables_document(
    tables: MixerTables, content_hash: str, generator_version: str,
    failure: tuple[MixerTables, ...] = (),
) -> dict[str, Any]:  # fmt: skip
    """The JSON object, as Python values (numbers as float, in table axis order); with
    failure tables, "failure_mix": one mix per rotor, that rotor failed (its other fields
    are the healthy table's; docs/mixer.md section 6)."""
    extra = {"failure_mix": [f.mix.tolist() for f in failure]} if failure else {}
    return {
        "format": FORMAT,
        "airframe": tables.airframe,
        "frame": tables.frame,
        "normalization": tables.normalization,
        "axes": list(tables.axes),
        "rotor_names": list(tables.rotor_names),
        "mix": tables.mix.tolist(),
        "effectiveness": tables.effectiveness.tolist(),
        "scales": dict(zip(tables.axes, tables.scales.tolist(), strict=True)),
        "scale_units": {axis: SCALE_UNITS[axis] for axis in tables.axes},
        "output_min": tables.output_min.tolist(),
        "output_max": tables.output_max.tolist(),
        "rank": tables.rank,
        "note": tables.note,
        "hash": content_hash,
        "hash_algorithm": "sha256 of the airframe file's bytes",
        "generator_version": generator_version,
        **extra,
    }


def tables_json(
    tables: MixerTables, content_hash: str, generator_version: str,
    failure: tuple[MixerTables, ...] = (),
) -> str:  # fmt: skip
    """The JSON text: two-space indent, one matrix row per line, a final newline."""
    document = tables_document(tables, content_hash, generator_version, failure)
    lines = []
    for key, value in document.items():
        if key in MATRIX_KEYS:
            rows = ",\n".join(f"    {json.dumps(row)}" for row in value)
            text = f"[\n{rows}\n  ]"
        elif key == "failure_mix":
            mixes = ",\n".join("    [\n" + ",\n".join(f"      {json.dumps(row)}" for row in mix)
                                + "\n    ]" for mix in value)  # fmt: skip
            text = f"[\n{mixes}\n  ]"
        else:
            text = json.dumps(value)
        lines.append(f"  {json.dumps(key)}: {text}")
    return "{\n" + ",\n".join(lines) + "\n}\n"


def _field(document: dict[str, Any], key: str, kind: type, path: str) -> Any:
    if key not in document:
        raise ValueError(f"{path}: not a mixer_py tables file: missing key {key!r}")
    value = document[key]
    if not isinstance(value, kind) or isinstance(value, bool):
        raise ValueError(f"{path}: key {key!r} must be a {kind.__name__}")
    return value


def load_tables_json(path: str | Path) -> MixerTables:
    """Read a file written by tables_json back into MixerTables (ValueError if malformed)."""
    label = str(path)
    text = read_input_text(path, TEXT_LIMIT, "a mixer tables file")  # AirframeError
    try:
        document = json.loads(text)
    except (RecursionError, ValueError) as exc:  # JSONDecodeError, an int of > 4300 digits
        raise ValueError(f"{label}: cannot read mixer tables: {exc}") from None
    if not isinstance(document, dict) or document.get("format") != FORMAT:
        raise ValueError(f"{label}: not a mixer_py tables file (no format {FORMAT!r})")
    axes = tuple(_field(document, "axes", list, label))
    scales = _field(document, "scales", dict, label)
    if set(scales) != set(axes):
        raise ValueError(f"{label}: the keys of 'scales' must be the axes {list(axes)}")
    try:
        return MixerTables(
            axes=axes,
            mix=np.array(_field(document, "mix", list, label), dtype=np.float64),
            effectiveness=np.array(
                _field(document, "effectiveness", list, label), dtype=np.float64
            ),
            output_min=np.array(_field(document, "output_min", list, label), dtype=np.float64),
            output_max=np.array(_field(document, "output_max", list, label), dtype=np.float64),
            scales=np.array([scales[a] for a in axes], dtype=np.float64),
            rotor_names=tuple(_field(document, "rotor_names", list, label)),
            airframe=_field(document, "airframe", str, label),
            frame=_field(document, "frame", str, label),
            normalization=_field(document, "normalization", str, label),
            rank=_field(document, "rank", int, label),
            note=_field(document, "note", str, label),
        )
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{label}: malformed mixer tables: {exc}") from None
