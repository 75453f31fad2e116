"""Writing mixer tables to files: a C++ header (`cpp_header`) or JSON (`json_tables`).

`generate_file` is what `mixer-py generate` does: read the airframe, make its tables,
render them and write the file atomically (nothing is half-written on error).
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import tempfile
from pathlib import Path
from typing import Literal

from ..airframe_file import load_airframe
from ..tables import Frame, MixerTables, Normalization, mixer_tables
from .cpp_header import cpp_header, cpp_identifier
from .json_tables import load_tables_json, tables_json

Format = Literal["cpp", "json"]
FORMATS: tuple[Format, ...] = ("cpp", "json")

__all__ = [
    "FORMATS",
    "Format",
    "cpp_header",
    "cpp_identifier",
    "file_sha256",
    "generate_file",
    "load_tables_json",
    "render",
    "tables_json",
    "write_atomic",
]


def file_sha256(path: str | Path) -> str:
    """sha256 hex digest of a file's bytes (the airframe's content hash)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def render(tables: MixerTables, fmt: Format, content_hash: str) -> str:
    """The file text in the given format, stamped with this mixer_py version."""
    from .. import __version__  # local: the package imports this module first

    if fmt == "cpp":
        return cpp_header(tables, content_hash, __version__)
    if fmt == "json":
        return tables_json(tables, content_hash, __version__)
    raise ValueError(f"unknown format {fmt!r} (one of {', '.join(FORMATS)})")


def write_atomic(path: str | Path, text: str) -> None:
    """Write text to path through a temporary file in the same folder and os.replace.

    An error (OSError with the path in its message) leaves path untouched.
    """
    target = Path(path)
    try:
        handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.")
    except OSError as exc:
        raise OSError(f"{target}: cannot write: {exc.strerror or exc}") from None
    try:
        with os.fdopen(handle, "w", encoding="utf-8", newline="\n") as stream:
            stream.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp makes 0600; give a normal file's mode
        os.replace(temporary, target)
    except OSError as exc:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise OSError(f"{target}: cannot write: {exc.strerror or exc}") from None


def generate_file(
    airframe_path: str | Path,
    output: str | Path,
    fmt: Format,
    frame: Frame | None = None,
    normalization: Normalization = "native",
) -> MixerTables:
    """Read the airframe, make its tables and write them; returns the tables.

    Raises AirframeError/ValueError (bad airframe, no table) or OSError (cannot write).
    """
    airframe = load_airframe(airframe_path)
    tables = mixer_tables(airframe, frame=frame, normalization=normalization)
    try:
        content_hash = file_sha256(airframe_path)
    except OSError as exc:
        raise OSError(f"{airframe_path}: cannot read: {exc.strerror or exc}") from None
    write_atomic(output, render(tables, fmt, content_hash))
    return tables
