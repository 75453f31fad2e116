"""Shared fixtures: paths to the repository's data and a writer for airframe files."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
AIRFRAMES = REPO / "airframes"
PX4_GEOMETRIES = REPO.parent / "shared" / "reference" / "px4-geometries"


@pytest.fixture
def write_airframe(tmp_path: Path) -> Callable[[str, str], Path]:
    """Write TOML text to tmp_path/name and return the path."""

    def write(text: str, name: str = "airframe.toml") -> Path:
        path = tmp_path / name
        path.write_text(text)
        return path

    return write
