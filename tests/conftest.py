"""Shared fixtures: paths to the repository's data and a writer for airframe files."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import pytest
from hypothesis import settings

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


# CI runs hypothesis derandomized: the same examples on every run, so that a landing
# cannot fail on a fresh random draw; local runs keep exploring new examples.
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")
