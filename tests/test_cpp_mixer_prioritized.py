"""The C++ prioritized allocator (cpp/include/mixer/prioritized.hpp) through the binding
against the numpy reference (python/mixer_py/mixer/reference_prioritized.py), on random
saturating demands for every airframe, healthy and with each rotor failed, and on NaN,
inf and 1e30 commands; and its settings (docs/prioritized.md section 2)."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import AIRFRAMES, PX4_GEOMETRIES
from lp_oracle import Table, motor_limits, prioritized_optimum
from mixer_py import _core, load_airframe, mixer_tables, reference_mix
from mixer_py.mixer import MixerSettings, cpp_mixer
from mixer_py.mixer.reference import TableArrays

PATHS = {
    "quad_x": AIRFRAMES / "quad_x.toml",
    "fx6": AIRFRAMES / "fx6.toml",
    "octa_x": AIRFRAMES / "octa_x.toml",
    "nfx6": AIRFRAMES / "nfx6.toml",
    "quad_deadcat": PX4_GEOMETRIES / "quad_deadcat.toml",
    "coax_x8": AIRFRAMES / "coax_x8.toml",
    "reversible_quad": AIRFRAMES / "reversible_quad.toml",
    "y6": AIRFRAMES / "y6.toml",  # coaxial pairs: parallel roll, pitch and thrust columns
    "hex_ppnnpn": AIRFRAMES / "hex_ppnnpn.toml",
}
TABLES = {name: mixer_tables(load_airframe(path)) for name, path in PATHS.items()}
ORDERS = [
    ("attitude", "thrust", "yaw", "force"),
    ("attitude", "yaw", "thrust", "force"),
    ("force", "attitude", "thrust", "yaw"),
]


def as_float32(tables):
    """The tables as the C++ mixer holds them (float32), for the float64 reference."""
    f = lambda a: np.asarray(a, dtype=np.float32).astype(np.float64)  # noqa: E731
    return TableArrays(tables.axes, f(tables.mix), f(tables.effectiveness),
                       f(tables.output_min), f(tables.output_max))  # fmt: skip


def both(tables, commands, stopped, **settings):
    """(C++ batch, reference result) for the same float32 commands and settings. The
    reference solves the float64 tables the C++ tables are rounded from: rounding to
    float32 turns y6's coaxial pairs (lower column 0.8 of the upper one in roll, pitch and
    thrust) 2e-8 rad off parallel (ratios 0.79999997 and 0.80000004), and on that table the
    exact optimum loses the yaw: with thrust fixed at its level's optimum, s_yaw rises
    5e7 times any slack on it (HiGHS: 0 at slack 0, 0.05 at 1e-9, 0.95 from 1e-7), which no
    float32 solver can resolve. On the other airframes both give the same figures."""
    commands = np.asarray(commands, dtype=np.float32)
    mixer = cpp_mixer(tables, MixerSettings("prioritized", **settings))
    mixer.set_stopped(list(stopped))
    got = mixer.mix_batch(commands)
    options = {k: v for k, v in settings.items() if k != "order"}
    order = settings.get("order", ORDERS[0])
    ref = reference_mix(tables, commands.astype(np.float64), algorithm="prioritized",
                        stopped=stopped, order=order, **options)  # fmt: skip
    return got, ref


def saturating(rng, tables, k):
    m = len(tables.axes)
    d = rng.uniform(-1.0, 1.0, (k, m))
    d[:, tables.axes.index("thrust")] = rng.uniform(0.0, 1.0, k)
    d[rng.random((k, m)) < 0.15] = 0.0
    return d


@pytest.mark.parametrize("name", TABLES)
def test_cpp_equals_the_reference_on_random_saturating_demands(name):
    tables = TABLES[name]
    n = tables.mix.shape[0]
    rng = np.random.default_rng(list(TABLES).index(name))
    errors, flags_equal, rows = [], 0, 0
    for failed in [None, *range(n)]:
        for budget, reserve in ((0.0, 0.0), (0.5, 0.2), (1.0, 0.0), (1.0, 0.2)):
            stopped = np.arange(n) == failed
            idle = float(rng.choice([0.0, 0.05]))
            order = ORDERS[int(rng.integers(len(ORDERS)))]
            got, ref = both(tables, saturating(rng, tables, 25), stopped, idle=idle,
                            budget=budget, yaw_reserve=reserve, order=order)  # fmt: skip
            outputs = np.abs(got.outputs - ref.outputs).max(axis=1)
            achieved = np.abs(got.achieved - ref.achieved).max(axis=1)
            errors.append(np.maximum(outputs, achieved))
            flags_equal += int(np.sum(got.flags == ref.flags))
            rows += got.flags.size
    error = np.concatenate(errors)
    assert flags_equal == rows
    # every row: the LP's last basis refined from A and its tie-break re-solved on its
    # active set (docs/prioritized.md section 3, "Conditioning")
    assert error.max() <= 1e-5, np.sort(error)[-5:]


def test_y6_keeps_the_yaw_its_coaxial_pairs_allow():
    # the reference, given the float32-rounded table, returned yaw 0 here (see both)
    tables = TABLES["y6"]
    demand = np.array([[-0.5751696, -0.46483637, 0.87843966, 0.89162132]], dtype=np.float32)
    got, ref = both(tables, demand, np.zeros(6, dtype=bool))
    lo, hi = motor_limits(tables.output_min, tables.output_max)
    posed = Table(tables.axes, tables.effectiveness, tables.mix, lo, hi)
    optimum = prioritized_optimum(posed, demand.astype(np.float64))
    assert optimum.s_yaw[0] > 0.9  # the oracle keeps most of the yaw (s_att 1 first)
    np.testing.assert_allclose(ref.achieved, optimum.achieved, atol=1e-6)
    np.testing.assert_allclose(got.achieved, optimum.achieved, atol=1e-5)
    np.testing.assert_allclose(got.outputs, ref.outputs, atol=1e-5)


@pytest.mark.parametrize("name", ["quad_x", "nfx6"])
def test_non_finite_and_huge_commands_equal_the_reference(name):
    tables = TABLES[name]
    n, m = tables.mix.shape
    rng = np.random.default_rng(9)
    commands = saturating(rng, tables, 200)
    special = rng.random(commands.shape) < 0.2
    commands[special] = rng.choice([np.nan, np.inf, -np.inf, 1e30, -1e30], special.sum())
    got, ref = both(tables, commands, np.zeros(n, dtype=bool), budget=0.5, yaw_reserve=0.2)
    assert np.all(np.isfinite(got.outputs)) and np.all((got.outputs >= 0) & (got.outputs <= 1))
    np.testing.assert_allclose(got.outputs, ref.outputs, atol=1e-5)
    np.testing.assert_allclose(got.achieved, ref.achieved, atol=1e-5)
    invalid = ~np.isfinite(commands).all(axis=1)
    assert np.array_equal(got.flags & _core.FLAG_INPUT_INVALID > 0, invalid)
    assert np.array_equal(got.flags, ref.flags) and m == len(tables.axes)


def test_infeasible_hover_is_flagged_and_clipped():
    # fx6 without rotor 2 and with idle: no torque-free output exists (docs/prioritized.md 1)
    tables = TABLES["fx6"]
    stopped = np.arange(6) == 2
    got, ref = both(tables, [[0.1, 0.0, 0.0, 0.5]], stopped, idle=0.05)
    assert got.flags[0] == _core.FLAG_ALLOCATION_INFEASIBLE == ref.flags[0]
    clip = reference_mix(as_float32(tables), [[0.1, 0.0, 0.0, 0.5]], algorithm="clip",
                         idle=0.05, stopped=stopped)  # fmt: skip
    np.testing.assert_allclose(got.outputs, clip.outputs, atol=1e-6)


def test_settings_are_properties_and_bad_values_raise():
    settings = MixerSettings("prioritized", budget=0.3, yaw_reserve=0.1, order=ORDERS[2])
    mixer = cpp_mixer(TABLES["quad_x"], settings)
    assert mixer.algorithm == "prioritized" and mixer.order == list(ORDERS[2])
    assert mixer.budget == pytest.approx(0.3) and mixer.yaw_reserve == pytest.approx(0.1)
    with pytest.raises(ValueError, match="budget must be in"):
        mixer.budget = 1.5
    with pytest.raises(ValueError, match="yaw_reserve must be in"):
        mixer.yaw_reserve = float("nan")
    with pytest.raises(ValueError, match="unknown group 'thrusts'"):
        mixer.order = ["attitude", "thrusts", "yaw", "force"]
    with pytest.raises(ValueError, match="'yaw' twice"):
        mixer.order = ["attitude", "yaw", "yaw", "force"]
    assert mixer.budget == pytest.approx(0.3) and mixer.order == list(ORDERS[2])
