"""Shared fixtures: paths to the repository's data and a writer for airframe files; the
C++ builds of the selected tests started as soon as they are collected (shared_builds)."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import settings

import shared_builds

REPO = Path(__file__).resolve().parents[1]
AIRFRAMES = REPO / "airframes"
PX4_GEOMETRIES = REPO.parent / "shared" / "reference" / "px4-geometries"

# PX4's compiled legacy quad_x table (_config_quad_x in the firmware): the oracle the
# mixer tests compare against. Rows front_right, rear_left, front_left, rear_right;
# columns roll, pitch, yaw, thrust (frd).
_R = 0.707107
PX4_QUAD_X_MIX = np.array(
    [[-_R, _R, 1.0, 1.0], [_R, -_R, 1.0, 1.0], [_R, _R, -1.0, 1.0], [-_R, -_R, -1.0, 1.0]]
)


def px4_quad_x_mixer(**config: object) -> Any:
    """The C++ mixer on PX4's quad_x table (effectiveness = its pseudo-inverse), with the
    given properties set (algorithm, airmode, idle, ...)."""
    from mixer_py import _core

    mixer = _core.Mixer(["roll", "pitch", "yaw", "thrust"], PX4_QUAD_X_MIX,
                        np.linalg.pinv(PX4_QUAD_X_MIX), np.zeros(4), np.ones(4))  # fmt: skip
    for name, value in config.items():
        setattr(mixer, name, value)
    return mixer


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


@pytest.hookimpl(trylast=True)
def pytest_collection_finish(session: pytest.Session) -> None:
    """Start the C++ builds of the selected tests now (tests/shared_builds.py): they compile
    on the cores the Python-only tests leave idle, and each test waits for its own."""
    shared_builds.start_session(session.config._tmp_path_factory.mktemp("builds"))
    if session.config.option.collectonly:
        return
    selected: dict[Any, set[str]] = {}
    for item in session.items:
        module = getattr(item, "module", None)
        if module is not None and hasattr(module, "prebuild"):
            selected.setdefault(module, set()).add(item.name)
    for module, names in selected.items():
        # a prebuild that fails leaves the build to its test, which reports what failed
        with contextlib.suppress(Exception):
            module.prebuild(names)


def pytest_sessionfinish(session: pytest.Session) -> None:
    shared_builds.end_session()
