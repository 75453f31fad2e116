"""The C++ prioritized allocator's closed form for flat tables (docs/prioritized.md section 3,
cpp/include/mixer/prioritized_facets.hpp): on every flat frame, healthy and with each rotor
failed, budgets 0 / 0.5 / 1, yaw reserves 0 / 0.2, idle 0 / 0.05, the default order (the
closed form's), every row equals the float64 numpy reference (an LP) within 1e-5 on
outputs and achieved, with the same flags."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import AIRFRAMES, PX4_GEOMETRIES
from mixer_py import load_airframe, mixer_tables
from test_cpp_mixer_prioritized import both, saturating

FLAT = {
    "quad_x": AIRFRAMES / "quad_x.toml",
    "hex_x": AIRFRAMES / "hex_x.toml",
    "octa_x": AIRFRAMES / "octa_x.toml",
    "quad_deadcat": PX4_GEOMETRIES / "quad_deadcat.toml",
    "coax_x8": AIRFRAMES / "coax_x8.toml",
    "reversible_quad": AIRFRAMES / "reversible_quad.toml",
    "quad_h": AIRFRAMES / "quad_h.toml",
}
SETTINGS = ((0.0, 0.0), (0.5, 0.2), (1.0, 0.0), (1.0, 0.2))


@pytest.mark.parametrize("name", FLAT)
def test_closed_form_equals_the_reference_on_every_row(name):
    tables = mixer_tables(load_airframe(FLAT[name]))
    assert tables.axes == ("roll", "pitch", "yaw", "thrust")  # the closed form's tables
    n = tables.mix.shape[0]
    rng = np.random.default_rng(101 + list(FLAT).index(name))
    worst, rows = 0.0, 0
    for failed in [None, *range(n)]:
        for k, (budget, reserve) in enumerate(SETTINGS):
            stopped = np.arange(n) == failed
            got, ref = both(tables, saturating(rng, tables, 40), stopped, idle=0.05 * (k % 2),
                            budget=budget, yaw_reserve=reserve)  # fmt: skip
            assert np.array_equal(got.flags, ref.flags)
            error = np.maximum(np.abs(got.outputs - ref.outputs).max(axis=1),
                               np.abs(got.achieved - ref.achieved).max(axis=1))  # fmt: skip
            worst, rows = max(worst, float(error.max())), rows + error.size
    assert rows == (n + 1) * len(SETTINGS) * 40
    assert worst <= 1e-5, worst
