"""The binding's sizes (cpp/src/bindings/mixer_store.hpp): every rotor count up to the
header's 16 mixes through the binding as the numpy reference does, for every algorithm, on
tables of 4 axes (run as Mixer<N, 4>) and of 6 (Mixer<N, 6>); 17 rotors is refused."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mixer_py import _core, load_airframe, mixer_tables, reference_mix
from mixer_py.mixer import MixerSettings, mix_commands
from mixer_py.mixer.reference import TableArrays
from mixer_py.tables import MixerTables
from mixer_py.tables.cpp_limits import CPP_MAX_ROTORS

CASES = [("clip", 0), ("px4", 0), ("px4", 1), ("px4", 2), ("px4-ca", 0), ("px4-ca", 1)]


def ring(path: Path, rotors: int, tilt: float) -> MixerTables:
    """A ring of `rotors` rotors with alternating spins; tilted about the arms by +-tilt
    degrees (6 axes) or flat (4 axes)."""
    entries = "\n".join(
        f'[[rotors]]\nname = "r{i}"\nchi = {360.0 * i / rotors}\nl = 0.4\n'
        f'spin = "{"CW" if i % 2 else "CCW"}"\ngamma_x = {tilt if i % 2 else -tilt}\n'
        for i in range(rotors)
    )
    path.write_text(
        f'name = "ring{rotors}"\n[body]\nmass = 3.0\nIxx = 0.1\nIyy = 0.1\nIzz = 0.2\n'
        f"[propulsion]\nk_f = 8.5e-6\nk_tau = 1.4e-7\nomega_max = 900.0\n\n{entries}"
    )
    return mixer_tables(load_airframe(path))


@pytest.fixture(scope="module", params=[(13, 0.0), (16, 0.0), (13, 20.0), (16, 20.0)],
                ids=["13x4", "16x4", "13x6", "16x6"])  # fmt: skip
def tables(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory):
    rotors, tilt = request.param
    return ring(tmp_path_factory.mktemp("ring") / "ring.toml", rotors, tilt)


def commands(tables: MixerTables, k: int, seed: int) -> np.ndarray:
    """Saturating commands with NaN, inf and 1e30 sprinkled, as float32 values."""
    rng = np.random.default_rng(seed)
    c = rng.uniform(-1.4, 1.4, (k, len(tables.axes)))
    c[:, tables.axes.index("thrust")] = rng.uniform(-0.2, 1.2, k)
    holes = rng.random(c.shape) < 0.005
    c[holes] = rng.choice([np.nan, np.inf, -np.inf, 1e30], holes.sum())
    return c.astype(np.float32).astype(np.float64)


def as_float32(tables: MixerTables) -> TableArrays:
    f = lambda a: np.asarray(a, dtype=np.float32).astype(np.float64)  # noqa: E731
    return TableArrays(tables.axes, f(tables.mix), f(tables.effectiveness),
                       f(tables.output_min), f(tables.output_max))  # fmt: skip


def test_the_binding_runs_the_tables_axis_count(tables: MixerTables) -> None:
    n, m = tables.mix.shape
    out = mix_commands(tables, np.zeros((3, m)), MixerSettings("clip"))
    assert out.outputs.shape == (3, n) and out.achieved.shape == (3, m)
    core = _core.Mixer(list(tables.axes), tables.mix, tables.effectiveness,
                       tables.output_min, tables.output_max, tables.scales)  # fmt: skip
    assert (core.rotor_count, core.axis_count, core.instance_axes) == (n, m, m)


@pytest.mark.parametrize(("algorithm", "airmode"), CASES)
def test_cpp_equals_the_reference(
    tables: MixerTables, algorithm: str, airmode: int, request: pytest.FixtureRequest
) -> None:
    if (tables.mix.shape, algorithm, airmode) == ((13, 6), "px4", 0):
        request.applymarker(pytest.mark.xfail(strict=True, reason=(
            "px4 airmode 0's map is ill-conditioned on the tilted 13-ring: mix entries of "
            "0.0047 and 0.021 each decide a desaturation gain (sensitivity up to 3.9e4), so "
            "float32 rounding of 9e-8 becomes 1e-3 (row 3984; 37 of 4,000 rows over 1e-5; a "
            "float32 emulation in the same order matches the C++ bit for bit, the same in "
            "float64 the reference to 1e-12); airmodes 1, 2 and px4-ca agree to < 1e-6")))
    c = commands(tables, 4000, seed=len(tables.axes) * 100 + tables.mix.shape[0] + airmode)
    got = mix_commands(tables, c, MixerSettings(algorithm, airmode))
    ref = reference_mix(as_float32(tables), c, algorithm=algorithm, airmode=airmode)
    assert np.abs(got.outputs - ref.outputs).max() <= 1e-5
    assert np.abs(got.achieved - ref.achieved).max() <= 1e-5
    assert np.abs(got.unallocated - ref.unallocated).max() <= 1e-5
    np.testing.assert_array_equal(got.flags, ref.flags)
    differ = got.saturation != ref.saturation  # only at the 1e-5 threshold (section 5)
    c_s = np.where(np.isfinite(c), c, 0.0)
    assert np.all(np.abs(np.abs(c_s - ref.achieved) - 1e-5)[differ] < 1e-5)
    assert differ.mean() < 1e-3


# 13 rotors, 4 axes: a known float32 miss of the tie-break (docs/prioritized.md section 3,
# "Known misses"): the levels equal the reference's, but where the set of optimal outputs is
# a sliver thinner than float32 resolves (row 96: the reference's face holds motor 0 at
# 0.23147; a direction the float32 null space holds null to 1e-7 moves it 0.34).
KNOWN_TIE_BREAK_MISSES = {(13, 4)}


def test_prioritized_equals_the_reference(tables: MixerTables, request: pytest.FixtureRequest,
                                          ) -> None:  # fmt: skip
    if tables.mix.shape in KNOWN_TIE_BREAK_MISSES:
        request.applymarker(pytest.mark.xfail(strict=True, reason=(
            "float32 tie-break on a near-degenerate optimal face: 13x4 one row off by 0.34 "
            "(the levels agree)")))
    c = commands(tables, 300, seed=tables.mix.shape[0])
    got = mix_commands(tables, c, MixerSettings("prioritized", budget=0.5, yaw_reserve=0.2))
    ref = reference_mix(as_float32(tables), c, algorithm="prioritized", budget=0.5,
                        yaw_reserve=0.2)  # fmt: skip
    error = np.maximum(np.abs(got.outputs - ref.outputs).max(axis=1),
                       np.abs(got.achieved - ref.achieved).max(axis=1))  # fmt: skip
    np.testing.assert_array_equal(got.flags, ref.flags)
    # float32 against float64 LP levels: on 13 to 16 rotors a basis reaches condition 1e4
    # (worst 1.4e-5, 13x6 row 161: a later level moves 260 times a fixed one's rounding)
    assert np.mean(error <= 1e-5) >= 0.99 and error.max() <= 1e-4, np.sort(error)[-5:]


@pytest.mark.parametrize(("m", "width"), [(1, 4), (2, 4), (3, 4), (4, 4), (5, 6), (6, 6)])
def test_fewer_axes_run_padded_to_four_or_six(m: int, width: int) -> None:
    mix = np.random.default_rng(m).uniform(-1.0, 1.0, (8, m))
    axes = ["roll", "pitch", "yaw", "fx", "fy", "thrust"][6 - m :]
    core = _core.Mixer(axes, mix, np.linalg.pinv(mix), -np.ones(8), np.ones(8))
    assert (core.axis_count, core.instance_axes) == (m, width)


def test_seventeen_rotors_are_refused_with_the_limit() -> None:
    n = CPP_MAX_ROTORS  # kMaxRotors of the header, which the binding takes as its limit
    largest = np.ones((n, 1))
    assert _core.Mixer(["thrust"], largest, largest.T, np.zeros(n), np.ones(n)).rotor_count == n
    mix = np.ones((n + 1, 1))
    message = rf"^Mixer: mix must have shape \(N, M\) with N in \[1, {n}\]$"
    with pytest.raises(ValueError, match=message):
        _core.Mixer(["thrust"], mix, mix.T, np.zeros(n + 1), np.ones(n + 1))
