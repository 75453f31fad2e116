"""The control allocator's normalization (`px4-ca`) on the parameters of real PX4 logs."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import PX4_GEOMETRIES, PX4_QUAD_X_MIX, REPO
from mixer_py import load_airframe, mixer_tables

ULOG = REPO.parent / "shared" / "reference" / "ulog"
S = np.sqrt(0.5)


def test_quad_x_log_gives_px4s_quad_x_table():
    """PX4's quad X table (roll and pitch +-0.7071, yaw +-1, thrust 1): the oracle is
    the firmware's compiled legacy table, which the allocator reproduces for this frame."""
    tables = mixer_tables(load_airframe(ULOG / "quad_x_fmuv6c_v1.16.json"),
                          normalization="px4-ca")  # fmt: skip
    assert tables.axes == ("roll", "pitch", "yaw", "thrust")
    assert tables.frame == "frd"
    np.testing.assert_allclose(tables.mix, PX4_QUAD_X_MIX, atol=1e-6)
    legacy = mixer_tables(load_airframe(PX4_GEOMETRIES / "quad_x.toml"), normalization="px4")
    np.testing.assert_allclose(tables.mix, legacy.mix, atol=1e-6)


def test_asymmetric_sitl_geometry():
    tables = mixer_tables(load_airframe(ULOG / "quad_sitl_v1.15dev.json"),
                          normalization="px4-ca")  # fmt: skip
    roll, pitch, yaw, thrust = tables.mix.T
    np.testing.assert_allclose(np.abs(roll), 0.4954, atol=5e-5)
    np.testing.assert_allclose(np.abs(pitch), S, atol=1e-6)
    # yaw is scaled by its largest entry: the long-arm pair gets 1, the other 0.7653
    np.testing.assert_allclose(sorted(np.abs(yaw)), [0.7653, 0.7653, 1.0, 1.0], atol=5e-5)
    assert yaw.max() == pytest.approx(1.0)
    np.testing.assert_allclose(thrust, 1.0, atol=1e-9)


def test_ca_and_legacy_normalizations_differ_where_px4s_do():
    """Legacy scales roll/pitch by the 2-norm over all N rotors; the allocator only over
    the n rotors that contribute. PX4's quad_plus shows the difference: only the two side
    rotors roll (n = 2 of N = 4), so the allocator's entries are sqrt(n / N) of PX4's
    legacy ones (legacy +-1, the firmware's quad_plus table; allocator +-0.7071)."""
    airframe = load_airframe(PX4_GEOMETRIES / "quad_plus.toml")
    legacy = mixer_tables(airframe, normalization="px4").mix[:, :2]
    ca = mixer_tables(airframe, normalization="px4-ca").mix[:, :2]
    contributing = np.abs(legacy) > 1e-3
    assert contributing.sum(axis=0).tolist() == [2, 2]
    np.testing.assert_allclose(np.abs(legacy[contributing]), 1.0, atol=1e-6)
    np.testing.assert_allclose(ca[contributing], legacy[contributing] * np.sqrt(2 / 4), rtol=1e-9)
    np.testing.assert_array_equal(ca[~contributing], 0.0)
