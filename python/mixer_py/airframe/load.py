"""`load_airframe`: the one entry point for every airframe format.

A PX4 parameter file or a PX4 legacy geometry file is recognised by its own keys and
handed to its reader; anything else is the native TOML format (docs/airframe-format.md).
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from ..common.errors import AirframeError
from ..common.inputs import TEXT_LIMIT, read_input_text
from .body_file import check_body_file, native_with_body, px4_with_body
from .model import Airframe
from .native import airframe_from_native
from .px4_geometry import airframe_from_px4_geometry, is_px4_geometry
from .px4_params import airframe_from_px4_params, looks_like_px4_params, read_px4_params


def read_text(path: str | Path) -> str:
    """The file's text, or an AirframeError naming the file (common.inputs: a regular
    file within the text limit, UTF-8, a byte-order mark dropped)."""
    return read_input_text(path, TEXT_LIMIT, "an airframe file")


def parse_toml(path: str | Path, text: str) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise AirframeError(path, f"not valid TOML: {exc}") from None
    except RecursionError:
        raise AirframeError(path, "not usable TOML: nested too deeply") from None
    except ValueError as exc:  # an integer of more than 4300 digits (int's own limit)
        raise AirframeError(path, f"not usable TOML: {exc}") from None


def load_airframe(path: str | Path, body: str | Path | None = None) -> Airframe:
    """Read any supported airframe file into the internal representation: the native
    TOML format, a PX4 legacy geometry file, or PX4 control-allocator parameters; `body`:
    a body file (airframe/body_file.py) giving or replacing the body and propulsion."""
    text = read_text(path)
    body_doc = None if body is None else read_body_file(body)
    if looks_like_px4_params(path, text):
        airframe = airframe_from_px4_params(read_px4_params(path, text), path)
    else:
        doc = parse_toml(path, text)
        if not is_px4_geometry(doc):
            if body is None or body_doc is None:
                return airframe_from_native(doc, path)
            return native_with_body(path, doc, body_doc, body)
        airframe = airframe_from_px4_geometry(doc, path)
    return airframe if body is None or body_doc is None else px4_with_body(airframe, body_doc, body)


def read_body_file(path: str | Path) -> dict[str, Any]:
    """A body file's document, every table checked (an error names the body file)."""
    doc = parse_toml(path, read_input_text(path, TEXT_LIMIT, "a body file"))
    check_body_file(doc, path)
    return doc
