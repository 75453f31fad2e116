"""The C++ prioritized allocator on square tables (cpp/include/mixer/prioritized_square.hpp,
docs/prioritized.md section 3): E square and E P = I, so u = P a and every level is an LP
in (s_att, s_yaw, s_force, t). On every square table of airframes/ and PX4's geometries
(NFX6, hex_star, the quads, PX4's tri_y), healthy and with each rotor failed, budgets 0 /
0.5 / 1, yaw reserves 0 / 0.2, idle 0 / 0.05 and the orders the other tests use: every row
equals the float64 numpy reference within 1e-5 on outputs and achieved, with the same flags."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import AIRFRAMES, PX4_GEOMETRIES
from mixer_py import load_airframe, mixer_tables
from test_cpp_mixer_prioritized import ORDERS, both, saturating

SQUARE = {
    "nfx6": AIRFRAMES / "nfx6.toml",
    "hex_star": AIRFRAMES / "hex_star.toml",
    "hex_tilt_x": PX4_GEOMETRIES / "extras" / "hex_tilt_x.toml",
    "quad_x": AIRFRAMES / "quad_x.toml",
    "quad_h": AIRFRAMES / "quad_h.toml",
    "reversible_quad": AIRFRAMES / "reversible_quad.toml",
    "quad_x_pusher": PX4_GEOMETRIES / "quad_x_pusher.toml",
    # no yaw axis: the binding pads it to 4 axes with a zero yaw column; the flat closed
    # form once took it for rank 4 and its ray casts read past their slabs (a crash)
    "tri_y": PX4_GEOMETRIES / "tri_y.toml",
}
BUDGETS = (0.0, 0.5, 1.0)
RESERVES = (0.0, 0.2)
ROWS = 16  # per setting: nfx6 has 7 x 3 x 2 x 3 settings, 2,016 rows


def worst_error(name, rows):
    """Every setting of the module docstring on `rows` saturating demands each: the flags
    must agree on every row; returns (worst error, rows compared, rows outside the mix)."""
    tables = mixer_tables(load_airframe(SQUARE[name]))
    n, m = tables.mix.shape
    assert n == m and np.linalg.matrix_rank(tables.effectiveness) == n  # a square table
    rng = np.random.default_rng(900 + list(SQUARE).index(name))
    worst, count, saturated = 0.0, 0, 0
    for failed in [None, *range(n)]:
        stopped = np.arange(n) == failed
        for budget in BUDGETS:
            for reserve in RESERVES:
                for k, order in enumerate(ORDERS):
                    idle = 0.05 * ((k + int(budget * 2)) % 2)
                    demand = saturating(rng, tables, rows)
                    got, ref = both(tables, demand, stopped, idle=idle, budget=budget,
                                    yaw_reserve=reserve, order=order)  # fmt: skip
                    assert np.array_equal(got.flags, ref.flags), (failed, budget, reserve, order)
                    error = np.maximum(np.abs(got.outputs - ref.outputs).max(axis=1),
                                       np.abs(got.achieved - ref.achieved).max(axis=1))  # fmt: skip
                    worst, count = max(worst, float(error.max())), count + error.size
                    mixed = demand.astype(np.float32) @ tables.mix.T.astype(np.float32)
                    saturated += int(np.sum(np.any((mixed < 0.0) | (mixed > 1.0), axis=1)))
    return worst, count, saturated


def test_nfx6_equals_the_reference_on_every_row():
    worst, count, saturated = worst_error("nfx6", ROWS)
    assert count == 7 * len(BUDGETS) * len(RESERVES) * len(ORDERS) * ROWS >= 2000
    assert saturated >= count // 2  # most rows reach the levels, not the closed form
    assert worst <= 1e-5, worst


@pytest.mark.parametrize("name", [name for name in SQUARE if name != "nfx6"])
def test_other_square_tables_equal_the_reference_on_every_row(name):
    worst, count, _ = worst_error(name, 6)
    assert count >= 400
    assert worst <= 1e-5, worst
