"""Invariants of the C++ mixer over random commands (fixed seeds, 10,000 per case), for
both algorithms and every airmode, on three tables: PX4's quad_x, a flat octorotor in
native normalization, and a fully actuated hexagon of reversible rotors. Also an
independent float64 numpy implementation of docs/mixer.md sections 2-5 as an oracle.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import pytest
from numpy.typing import NDArray

from conftest import PX4_QUAD_X_MIX
from mixer_py import _core

Array = NDArray[np.float64]
K = 10_000
FLT_EPSILON = 1.1920929e-7
AXES4 = ["roll", "pitch", "yaw", "thrust"]
AXES6 = ["roll", "pitch", "yaw", "fx", "fy", "thrust"]
ALGORITHMS = [("clip", 0)] + [(a, m) for a in ("px4", "px4-ca") for m in (0, 1, 2)]


class Table(NamedTuple):
    axes: list[str]
    mix: Array
    effectiveness: Array
    output_min: Array
    output_max: Array


def quad_x() -> Table:
    mix = PX4_QUAD_X_MIX
    return Table(AXES4, mix, np.linalg.pinv(mix), np.zeros(4), np.ones(4))


def octo_flat() -> Table:
    """Eight rotors on a circle, alternating spin, native normalization (mixer.md 1)."""
    chi = np.deg2rad(22.5 + 45.0 * np.arange(8))
    spin = np.where(np.arange(8) % 2 == 0, 1.0, -1.0)
    e_phys = np.vstack([np.sin(chi), -np.cos(chi), 0.05 * spin, np.ones(8)])
    mix_phys = np.linalg.pinv(e_phys)
    s_rp = 0.5 / np.abs(mix_phys[:, :2]).max()
    scales = np.array([s_rp, s_rp, 0.5 / np.abs(mix_phys[:, 2]).max(), 1 / mix_phys[:, 3].max()])
    return Table(AXES4, mix_phys * scales, e_phys / scales[:, None], np.zeros(8), np.ones(8))


def hex_reversible() -> Table:
    """Six reversible rotors, mix = Q diag(s) with Q the orthonormal hexagon basis."""
    chi = np.deg2rad(60.0 * np.arange(6))
    a, b = np.sqrt(2 / 6), np.sqrt(1 / 6)
    q = np.column_stack(
        [
            a * np.sin(chi),
            a * np.cos(chi),
            b * (-1.0) ** np.arange(6),
            a * np.cos(2 * chi),
            a * np.sin(2 * chi),
            b * np.ones(6),
        ]
    )
    s = np.array([0.5, 0.5, 0.4, 0.3, 0.3, 1.5])
    return Table(AXES6, q * s, (q / s).T, -np.ones(6), np.ones(6))


TABLES = {"quad_x": quad_x(), "octo": octo_flat(), "hex6": hex_reversible()}
CASES = [(t, a, m) for t in TABLES for a, m in ALGORITHMS]


def make(
    table: Table, algorithm: str, airmode: int, f: float = 0.0, idle: float = 0.0, slew: float = 0.0
) -> _core.Mixer:
    mixer = _core.Mixer(
        table.axes, table.mix, table.effectiveness, table.output_min, table.output_max
    )
    mixer.algorithm, mixer.airmode = algorithm, airmode
    mixer.thrust_model_factor, mixer.idle, mixer.slew_rate = f, idle, slew
    return mixer


def random_commands(table: Table, rng: np.random.Generator, spread: float = 1.4) -> Array:
    c = rng.uniform(-spread, spread, size=(K, len(table.axes)))
    c[:, -1] = rng.uniform(-0.2, 1.2, size=K)  # thrust is the last axis in every table
    return c


def with_specials(c: Array, rng: np.random.Generator) -> Array:
    specials = np.array([np.nan, np.inf, -np.inf, 1e30, -1e30, 1e300, -1e300, 1e-45])
    mask = rng.random(c.shape) < 0.1
    c = c.copy()
    c[mask] = rng.choice(specials, size=int(mask.sum()))
    return c


def command_limits(table: Table, f: float) -> tuple[Array, Array]:
    y_min = np.where(table.output_min < 0, -1.0, 0.0)
    return y_min, np.ones_like(y_min)


@pytest.mark.parametrize(("table", "algorithm", "airmode"), CASES)
def test_outputs_finite_and_inside_limits_for_any_input(
    table: str, algorithm: str, airmode: int
) -> None:
    t = TABLES[table]
    rng = np.random.default_rng(1)
    commands = with_specials(random_commands(t, rng, spread=3.0), rng)
    for f, idle in ((0.0, 0.0), (0.35, 0.06)):
        out = make(t, algorithm, airmode, f, idle).mix_batch(commands)
        y_min, y_max = command_limits(t, f)
        assert np.all(np.isfinite(out.outputs)) and np.all(np.isfinite(out.achieved))
        assert np.all((out.outputs >= y_min) & (out.outputs <= y_max))
        idle_floor = np.where(t.output_min < 0, -1.0, idle) - 1e-7
        assert np.all(out.outputs >= idle_floor)
        invalid = ~np.all(np.isfinite(commands), axis=1)
        np.testing.assert_array_equal(out.flags & _core.FLAG_INPUT_INVALID > 0, invalid)
        assert invalid.sum() > 1000


@pytest.mark.parametrize(("table", "algorithm", "airmode"), CASES)
def test_attainable_demand_is_delivered(table: str, algorithm: str, airmode: int) -> None:
    t = TABLES[table]
    rng = np.random.default_rng(2)
    commands = rng.uniform(-0.08, 0.08, size=(K, len(t.axes)))
    commands[:, -1] += 0.5
    for f, idle in ((0.0, 0.0), (0.4, 0.05)):
        out = make(t, algorithm, airmode, f, idle).mix_batch(commands)
        np.testing.assert_allclose(out.achieved, commands, rtol=0, atol=1e-5)
        np.testing.assert_allclose(out.unallocated, 0.0, atol=1e-5)
        assert np.all(out.saturation == 0)
        assert np.all(out.motor_limit == 0)


@pytest.mark.parametrize(("table", "algorithm", "airmode"), CASES)
def test_saturation_agrees_with_unallocated(table: str, algorithm: str, airmode: int) -> None:
    t = TABLES[table]
    rng = np.random.default_rng(3)
    commands = random_commands(t, rng).astype(np.float32)
    out = make(t, algorithm, airmode).mix_batch(commands)
    tol = np.float32(1e-5)
    expected = np.where(
        commands > out.achieved + tol, 1, np.where(commands < out.achieved - tol, -1, 0)
    )
    np.testing.assert_array_equal(out.saturation, expected)  # section 5, before clamping
    lower = np.where(np.array(t.axes) == "thrust", 0.0, -1.0)
    inside = (commands >= lower) & (commands <= 1.0)  # here demand == sanitized command
    sat, unal = out.saturation[inside], out.unallocated[inside]
    assert np.all(unal[sat == 1] > 9e-6) and np.all(unal[sat == -1] < -9e-6)
    assert np.all(np.abs(unal[sat == 0]) <= 1.1e-5)
    assert np.mean(sat != 0) > 0.01  # the commands do saturate


def test_thrust_model_round_trip() -> None:
    rng = np.random.default_rng(4)
    t = np.concatenate([rng.uniform(-1, 1, K), [0.0, 1.0, -1.0, 1e-30, 1e-6]])
    f = np.concatenate([rng.uniform(0, 1, K), [1.0, 1.0, 0.0, 1.0, 1e-4]])
    t32, f32 = t.astype(np.float32), f.astype(np.float32)
    y = _core.command_from_thrust(t32, f32)
    back = _core.thrust_from_command(y, f32)
    np.testing.assert_allclose(back, t32, rtol=1e-6, atol=1e-37)
    np.testing.assert_array_equal(_core.command_from_thrust(-t32, f32), -y)  # odd
    # the spec's form of the inverse, in float64
    f64, t64 = f32.astype(float), t32.astype(float)
    with np.errstate(divide="ignore", invalid="ignore"):
        root = (-(1 - f64) + np.sqrt((1 - f64) ** 2 + 4 * f64 * np.abs(t64))) / (2 * f64)
    spec = np.where(f64 == 0, t64, np.sign(t64) * root)
    np.testing.assert_allclose(y, spec, rtol=1e-5, atol=1e-6)
    assert np.all(np.abs(y) <= 1.0)


@pytest.mark.parametrize(("table", "algorithm", "airmode"), CASES)
def test_outputs_produce_the_reported_thrust(table: str, algorithm: str, airmode: int) -> None:
    t = TABLES[table]
    rng = np.random.default_rng(5)
    f = 0.45
    out = make(t, algorithm, airmode, f, 0.07).mix_batch(random_commands(t, rng))
    y = out.outputs.astype(float)
    np.testing.assert_allclose(out.thrust, f * y * np.abs(y) + (1 - f) * y, atol=1e-6)
    achieved = out.thrust.astype(float) @ t.effectiveness.T
    np.testing.assert_allclose(out.achieved, achieved, atol=2e-6)


@pytest.mark.parametrize(("table", "algorithm", "airmode"), CASES)
def test_slew_limit(table: str, algorithm: str, airmode: int) -> None:
    t = TABLES[table]
    rng = np.random.default_rng(6)
    commands = random_commands(t, rng)
    rate, dt = 25.0, 0.002  # at most 0.05 per cycle
    step = np.float32(rate) * np.float32(dt)
    free = make(t, algorithm, airmode, 0.3, 0.05).mix_batch(commands)
    slewed = make(t, algorithm, airmode, 0.3, 0.05, slew=rate).mix_batch(commands, dt)
    np.testing.assert_array_equal(slewed.outputs[0], free.outputs[0])  # first cycle free
    moves = np.diff(slewed.outputs.astype(float), axis=0)
    assert np.all(np.abs(moves) <= step + 1e-6)
    prev = slewed.outputs[:-1].astype(float)
    expected = np.clip(free.outputs[1:], prev - step, prev + step)  # the same target
    np.testing.assert_allclose(slewed.outputs[1:], expected, atol=1e-6)
    limited = np.any(np.abs(free.outputs[1:] - prev) > step + 1e-6, axis=1)
    flagged = (slewed.flags[1:] & _core.FLAG_SLEW_LIMITED) > 0
    assert np.all(flagged[limited]) and limited.sum() > K // 4
    assert not np.any(flagged[np.all(np.abs(free.outputs[1:] - prev) < step - 1e-6, axis=1)])


@pytest.mark.parametrize(("table", "algorithm", "airmode"), CASES)
def test_stopped_motors_output_zero(table: str, algorithm: str, airmode: int) -> None:
    t = TABLES[table]
    rng = np.random.default_rng(7)
    n = len(t.output_min)
    mixer = make(t, algorithm, airmode, 0.2, 0.08)
    for mask in (1, 0b101, (1 << n) - 1):
        mixer.set_stopped(mask)
        stopped = np.array([(mask >> i) & 1 == 1 for i in range(n)])
        out = mixer.mix_batch(with_specials(random_commands(t, rng), rng)[:2000])
        assert np.all(out.outputs[:, stopped] == 0.0) and np.all(out.thrust[:, stopped] == 0.0)
        assert np.all(out.motor_limit[:, stopped] == 2)
        assert np.all(out.motor_limit[:, ~stopped] != 2)
        running = out.outputs[:, ~stopped]
        assert np.all(running >= np.where(t.output_min[~stopped] < 0, -1.0, 0.08) - 1e-7)


# ---------------------------------------------------------------------------------------
# Independent float64 oracle, written from docs/mixer.md alone.


def gain(v: Array, x: Array, lo: Array, hi: Array, floor: float) -> Array:
    usable = np.abs(v) >= floor
    vs = np.where(usable, v, 1.0)
    k = np.where(x < lo, (lo - x) / vs, 0.0) + np.where(x > hi, (hi - x) / vs, 0.0)
    k = np.where(usable, k, 0.0)
    return np.asarray(np.minimum(k.min(axis=1), 0.0) + np.maximum(k.max(axis=1), 0.0))


def desaturate(
    v: Array, x: Array, lo: Array, hi: Array, floor: float, reduce_only: bool = False
) -> Array:
    k1 = gain(v, x, lo, hi, floor)
    x1 = x + k1[:, None] * v
    x2 = x1 + 0.5 * gain(v, x1, lo, hi, floor)[:, None] * v
    return np.where((reduce_only & (k1 > 0))[:, None], x, x2)


def px4(table: Table, d: Array, airmode: int, headroom: float, allocator: bool) -> Array:
    """Section 3; allocator: section 3.1 (entries below 0.2 skipped, headroom * (hi - lo))."""

    def col(a: str) -> Array:
        return table.mix[:, table.axes.index(a)] if a in table.axes else np.zeros(len(table.mix))

    def dem(a: str) -> Array:
        return d[:, table.axes.index(a)][:, None] if a in table.axes else np.zeros((len(d), 1))

    floor = 0.2 if allocator else FLT_EPSILON
    lo, hi = table.output_min, table.output_max
    x = np.zeros((len(d), len(table.mix)))
    for a in ("roll", "pitch", "fx", "fy", "thrust"):
        x = x + dem(a) * col(a)
    if airmode == 2:
        x = desaturate(col("thrust"), x + dem("yaw") * col("yaw"), lo, hi, floor)
        return desaturate(col("yaw"), x, lo, hi, floor)
    if airmode == 1:
        x = desaturate(col("thrust"), x, lo, hi, floor)
    else:
        x = desaturate(col("thrust"), x, lo, hi, floor, reduce_only=True)
        for a in ("roll", "pitch", "fx", "fy"):
            x = desaturate(col(a), x, lo, hi, floor)
    yaw_hi = hi + (headroom * (hi - lo) if allocator else headroom)
    x = desaturate(col("yaw"), x + dem("yaw") * col("yaw"), lo, yaw_hi, floor)
    return desaturate(col("thrust"), x, lo, hi, floor, reduce_only=True)


def oracle(
    table: Table,
    commands: Array,
    algorithm: str,
    airmode: int,
    f: float,
    idle: float,
    rate: float,
    dt: float,
) -> dict[str, NDArray[Any]]:
    # the binding's float32 conversion: finite values beyond the float range saturate
    c = np.where(np.isfinite(commands), np.clip(commands, -3.4e38, 3.4e38), commands)
    c = c.astype(np.float32).astype(float)
    finite = np.isfinite(c)
    cs = np.where(finite, c, 0.0)
    d = np.clip(cs, np.where(np.array(table.axes) == "thrust", 0.0, -1.0), 1.0)
    t_idle = f * idle**2 + (1 - f) * idle
    lo = np.where(table.output_min < 0, table.output_min, np.maximum(table.output_min, t_idle))
    x = (
        d @ table.mix.T
        if algorithm == "clip"
        else px4(table, d, airmode, 0.15, algorithm == "px4-ca")
    )
    x = np.clip(x, lo, table.output_max)
    if f == 0:
        y = x
    else:
        y = np.sign(x) * (-(1 - f) + np.sqrt((1 - f) ** 2 + 4 * f * np.abs(x))) / (2 * f)
    for k in range(1, len(y)):
        if rate > 0:
            y[k] = np.clip(y[k], y[k - 1] - rate * dt, y[k - 1] + rate * dt)
    thrust = f * y * np.abs(y) + (1 - f) * y
    achieved = thrust @ table.effectiveness.T
    return {
        "outputs": y,
        "thrust": thrust,
        "achieved": achieved,
        "unallocated": d - achieved,
        "sanitized": cs,
        "invalid": np.asarray(~finite.all(axis=1)),
    }


@pytest.mark.parametrize(("table", "algorithm", "airmode"), CASES)
@pytest.mark.parametrize(
    ("f", "idle", "rate", "dt"), [(0.0, 0.0, 0.0, 0.0), (0.4, 0.06, 30.0, 0.004)]
)
def test_matches_independent_oracle(
    table: str, algorithm: str, airmode: int, f: float, idle: float, rate: float, dt: float
) -> None:
    t = TABLES[table]
    rng = np.random.default_rng(8)
    commands = with_specials(random_commands(t, rng), rng)
    out = make(t, algorithm, airmode, f, idle, rate).mix_batch(commands, dt)
    ref = oracle(
        t,
        commands,
        algorithm,
        airmode,
        np.float32(f).item(),
        np.float32(idle).item(),
        rate,
        np.float32(dt).item(),
    )
    for field in ("outputs", "thrust", "achieved", "unallocated"):
        np.testing.assert_allclose(
            getattr(out, field), ref[field], rtol=0, atol=2e-5, err_msg=field
        )
    np.testing.assert_array_equal(out.flags & _core.FLAG_INPUT_INVALID > 0, ref["invalid"])
    gap = ref["sanitized"] - ref["achieved"]
    clear = np.abs(np.abs(gap) - 1e-5) > 5e-6  # away from the tolerance band
    expected = np.where(gap > 1e-5, 1, np.where(gap < -1e-5, -1, 0))
    np.testing.assert_array_equal(out.saturation[clear], expected[clear])
    assert clear.mean() > 0.9


@pytest.mark.parametrize("airmode", [0, 1, 2])
def test_px4_ca_equals_px4_on_px4_quad_x(airmode: int) -> None:
    """Section 3.1: with [0, 1] outputs and entries above 0.2 the flavours agree."""
    t = TABLES["quad_x"]
    commands = with_specials(random_commands(t, np.random.default_rng(9)), np.random.default_rng(9))
    legacy = make(t, "px4", airmode).mix_batch(commands)
    allocator = make(t, "px4-ca", airmode).mix_batch(commands)
    for name in legacy._fields:
        np.testing.assert_array_equal(getattr(allocator, name), getattr(legacy, name))


def test_px4_ca_parts_from_px4_on_weak_entries_and_reversible_rotors() -> None:
    t = TABLES["hex6"]  # entries of 0.14 (below 0.2) and outputs in [-1, 1]
    assert np.any((np.abs(t.mix) > 1e-6) & (np.abs(t.mix) < 0.2))
    commands = random_commands(t, np.random.default_rng(10), spread=3.0)  # saturating
    legacy = make(t, "px4", 0).mix_batch(commands)
    allocator = make(t, "px4-ca", 0).mix_batch(commands)
    assert np.mean(np.any(np.abs(allocator.outputs - legacy.outputs) > 1e-4, axis=1)) > 0.03
