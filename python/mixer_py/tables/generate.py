"""`mixer-py generate`: read the airframe, make its tables, render them in a format and
write the file atomically (nothing is half-written on error)."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from ..airframe import load_airframe
from ..common.files import file_sha256, write_atomic
from ..common.version import __version__
from .build import mixer_tables
from .cpp_header import cpp_header
from .cpp_limits import check_cpp_usable
from .failure_tables import failure_tables
from .json_tables import tables_json
from .model import Frame, MixerTables, Normalization

Format = Literal["cpp", "json"]
FORMATS: tuple[Format, ...] = ("cpp", "json")


def render(
    tables: MixerTables, fmt: Format, content_hash: str, failure: tuple[MixerTables, ...] = ()
) -> str:
    """The file text in the given format, stamped with this mixer_py version; failure: the
    failure tables to add (failure_tables.py), or () for none."""
    if fmt == "cpp":
        return cpp_header(tables, content_hash, __version__, failure)
    if fmt == "json":
        return tables_json(tables, content_hash, __version__, failure)
    raise ValueError(f"unknown format {fmt!r} (one of {', '.join(FORMATS)})")


def generate_file(
    airframe_path: str | Path,
    output: str | Path,
    fmt: Format,
    frame: Frame | None = None,
    normalization: Normalization = "native",
    with_failure_tables: bool = False,
) -> MixerTables:
    """Read the airframe, make its tables (and, when asked, one failure table per rotor:
    failure_tables.py) and write them; returns the healthy tables.

    Raises AirframeError/ValueError (bad airframe, no table, a table the C++ mixer cannot
    use: tables.cpp_limits) or OSError (cannot write).
    """
    airframe = load_airframe(airframe_path)
    tables = mixer_tables(airframe, frame=frame, normalization=normalization)
    check_cpp_usable(tables, str(airframe_path))
    try:
        content_hash = file_sha256(airframe_path)
    except OSError as exc:
        raise OSError(f"{airframe_path}: cannot read: {exc.strerror or exc}") from None
    failure = failure_tables(airframe, tables) if with_failure_tables else ()
    for table in failure:
        check_cpp_usable(table, str(airframe_path))
    write_atomic(output, render(tables, fmt, content_hash, failure))
    return tables
