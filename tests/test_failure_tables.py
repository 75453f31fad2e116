"""Failure tables (docs/mixer.md section 6): `generate --failure-tables`, tables.failure_tables,
mixer/failover.hpp's FailoverMixer (C++ alone and through the binding), `mix` and `sim
--failure-tables`."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from conftest import AIRFRAMES, REPO
from mixer_py import _core, load_airframe
from mixer_py.allocation import allocation_matrix
from mixer_py.cli import main
from mixer_py.mixer import MixerSettings, cpp_mixer, failover_mixer, mix_commands
from mixer_py.sim.loop import ExitStatus, run_closed_loop
from mixer_py.sim.metrics import metrics
from mixer_py.sim.scenarios import scenario
from mixer_py.tables import FRD_SIGN, failure_tables, mixer_tables

WRENCH_ROW = {"roll": 3, "pitch": 4, "yaw": 5, "fx": 0, "fy": 1, "thrust": 2}  # fx fy fz tx ty tz
FRAMES = ("quad_x", "fx6", "octa_x", "nfx6", "coax_x8", "reversible_quad", "quad_vtail")
CASES = [(name, norm) for name in FRAMES for norm in ("native", "px4")]
STRICT = ["-std=c++17", "-O1", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-Wdouble-promotion",
          "-fno-exceptions", "-fno-rtti"]  # fmt: skip


def reduced_effectiveness(name: str, norm: str, rotor: int) -> np.ndarray:
    """E_i, 6 x N, worked out here from eq. 28: Gamma_B diag(omega_max^2) with rotor i's
    column zero, its rows in the table's frame (frd signs for px4 tables) and in command
    units for the table axes (over the scales); rows 0..M-1 are the table axes in order,
    the other wrench rows follow (where the table must make nothing)."""
    airframe = load_airframe(AIRFRAMES / f"{name}.toml")
    tables = mixer_tables(airframe, normalization=norm)  # type: ignore[arg-type]
    omega_max = np.array([r.omega_max for r in airframe.rotors])
    gamma = allocation_matrix(airframe) * omega_max**2
    gamma[:, rotor] = 0.0
    rows = [(FRD_SIGN[a] if tables.frame == "frd" else 1.0) * gamma[WRENCH_ROW[a]] / scale
            for a, scale in zip(tables.axes, tables.scales, strict=True)]  # fmt: skip
    rest = [gamma[r] for r in range(6) if r not in {WRENCH_ROW[a] for a in tables.axes}]
    return np.array(rows + rest)


@pytest.mark.parametrize(("name", "norm"), CASES)
def test_each_failure_table_is_the_pseudo_inverse_of_the_remaining_rotors(name, norm):
    """Row i is 0; E_i p = the axis' unit command (and nothing on the other wrench rows) for
    every axis the other rotors can still make alone, to 1e-6; every column is the
    minimum-norm one (in E_i's row space): together, the pseudo-inverse's column."""
    airframe = load_airframe(AIRFRAMES / f"{name}.toml")
    tables = mixer_tables(airframe, normalization=norm)  # type: ignore[arg-type]
    failures = failure_tables(airframe, tables)
    assert len(failures) == airframe.rotor_count
    m = len(tables.axes)
    target = np.vstack([np.diag(tables.scales), np.zeros((6 - m, m))])  # wrench per unit
    for rotor, table in enumerate(failures):
        p, e = table.mix, reduced_effectiveness(name, norm, rotor)
        assert np.all(p[rotor] == 0.0)  # the failed rotor's row is exactly 0
        for field in ("axes", "effectiveness", "output_min", "output_max", "scales"):
            assert np.array_equal(getattr(table, field), getattr(tables, field)), field
        product, alone = e @ p, 0
        for k in range(m):
            unit = np.eye(6)[k]
            x, *_ = np.linalg.lstsq(e, unit, rcond=None)
            if np.linalg.norm(e @ x - unit) < 1e-9:  # the other rotors make axis k alone
                alone += 1
                assert np.max(np.abs(product[:, k] - unit)) <= 1e-6, (rotor, tables.axes[k])
        if np.linalg.matrix_rank(e) == m:  # nothing lost: E_i p = I on every axis
            assert alone == m
        # the pseudo-inverse's column, also where an axis is lost: least squares in
        # wrench units (normal equations) and minimum norm (in the row space of E_i)
        physical = e.copy()
        physical[:m] *= tables.scales[:, None]
        residual = physical.T @ (physical @ p - target)
        assert np.max(np.abs(residual)) <= 1e-9 * np.abs(physical).max() ** 2 * np.abs(p).max()
        _, sigma, vt = np.linalg.svd(e)
        null = vt[int(np.sum(sigma > 1e-9 * sigma[0])):]
        assert np.max(np.abs(null @ p)) <= 1e-9 * max(1.0, np.abs(p).max())


def test_a_flat_hexarotor_loses_full_rank_nowhere_and_a_quad_loses_yaw():
    """fx6 keeps roll, pitch, yaw and thrust after any single failure (E_i p_i = I); quad_x
    keeps roll, pitch and thrust only, its yaw column being the least-squares one."""
    fx6 = load_airframe(AIRFRAMES / "fx6.toml")
    for rotor, table in enumerate(failure_tables(fx6, mixer_tables(fx6))):
        p = table.mix
        e = reduced_effectiveness("fx6", "native", rotor)
        assert np.allclose(e @ p, np.eye(6)[:, :4], atol=1e-9)
    quad = load_airframe(AIRFRAMES / "quad_x.toml")
    p = failure_tables(quad, mixer_tables(quad))[0].mix
    product = reduced_effectiveness("quad_x", "native", 0) @ p
    assert abs(product[2, 2] - 1.0) > 0.1  # yaw is not attainable alone any more


def test_generated_header_and_json_hold_the_failure_tables_and_compile_with_werror(tmp_path):
    airframe = AIRFRAMES / "fx6.toml"
    header, doc = tmp_path / "fx6_tables.hpp", tmp_path / "fx6.json"
    assert main(["generate", str(airframe), "--format", "cpp", "-o", str(header),
                 "--failure-tables"]) == 0  # fmt: skip
    assert main(["generate", str(airframe), "--format", "json", "-o", str(doc),
                 "--failure-tables"]) == 0  # fmt: skip
    tables = mixer_tables(load_airframe(airframe))
    failures = failure_tables(load_airframe(airframe), tables)
    document = json.loads(doc.read_text())
    assert [np.array(m).tolist() for m in document["failure_mix"]] == [
        f.mix.tolist() for f in failures]  # fmt: skip
    plain = tmp_path / "plain.hpp"
    assert main(["generate", str(airframe), "--format", "cpp", "-o", str(plain)]) == 0
    assert "failure_tables" not in plain.read_text() and "failure_tables[6]" in header.read_text()
    program = tmp_path / "main.cpp"
    program.write_text(CPP_MAIN)
    built = subprocess.run(["g++", *STRICT, "-I", str(REPO / "cpp" / "include"), "-I",
                            str(tmp_path), "-I", "/usr/include/eigen3", str(program), "-o",
                            str(tmp_path / "main")], capture_output=True, text=True,
                           check=False, timeout=300)  # fmt: skip
    assert built.returncode == 0, built.stderr
    run = subprocess.run([str(tmp_path / "main")], capture_output=True, text=True, timeout=30)
    assert run.returncode == 0, run.stdout


# For each rotor and algorithm (clip, px4): the FailoverMixer's first cycle after the
# rotor is marked stopped equals a plain Mixer on that rotor's failure table, bit for bit;
# before it, and with two rotors stopped, it equals the healthy Mixer.
CPP_MAIN = """#include <cstdio>
#include <cstring>
#include "mixer/mixer.hpp"
#include "fx6_tables.hpp"
namespace t = mixer_tables::fx6;
static bool same(const mixer::MixResult<6, 4>& a, const mixer::MixResult<6, 4>& b) {
  return std::memcmp(a.outputs, b.outputs, sizeof a.outputs) == 0 &&
         std::memcmp(a.achieved, b.achieved, sizeof a.achieved) == 0;
}
int main() {
  const float command[4] = {0.3f, -0.2f, 0.4f, 0.55f};
  for (int algorithm = 0; algorithm < 2; ++algorithm) {
    mixer::MixerConfig config;
    config.algorithm = algorithm == 0 ? mixer::Algorithm::Clip : mixer::Algorithm::Px4;
    const mixer::FailoverMixer<6, 4> failover(t::tables, t::failure_tables, config);
    const mixer::Mixer<6, 4> healthy(t::tables, config);
    for (int i = 0; i < 6; ++i) {
      mixer::MixerState<6> state, plain;
      mixer::MixResult<6, 4> a{}, b{};
      failover.mix(state, command, 0.001f, a);
      healthy.mix(plain, command, 0.001f, b);
      if (!same(a, b)) { std::printf("healthy %d\\n", i); return 1; }
      state.stopped[i] = plain.stopped[i] = true;
      failover.mix(state, command, 0.001f, a);
      const mixer::Mixer<6, 4> failed(t::failure_tables[i], config);
      failed.mix(plain, command, 0.001f, b);
      if (!same(a, b) || a.outputs[i] != 0.0f) { std::printf("failed %d\\n", i); return 2; }
      state.stopped[(i + 1) % 6] = plain.stopped[(i + 1) % 6] = true;
      failover.mix(state, command, 0.001f, a);
      healthy.mix(plain, command, 0.001f, b);
      if (!same(a, b)) { std::printf("two %d\\n", i); return 3; }
    }
  }
  static_assert(mixer::single_stopped<3>({false, true, false}) == 1, "one");
  static_assert(mixer::single_stopped<3>({true, true, false}) == -2, "two");
  return 0;
}
"""


@pytest.mark.parametrize("algorithm", ["clip", "px4", "px4-ca"])
def test_the_binding_switches_in_the_cycle_the_stopped_mask_is_set(algorithm):
    airframe = load_airframe(AIRFRAMES / "octa_x.toml")
    tables = mixer_tables(airframe)
    failures = failure_tables(airframe, tables)
    settings = MixerSettings(algorithm=algorithm, airmode=1)
    rng = np.random.default_rng(9)
    commands = np.column_stack([rng.uniform(-0.6, 0.6, (40, 3)), rng.uniform(0.2, 0.8, 40)])
    failover = failover_mixer(tables, failures, settings)
    for k, command in enumerate(commands):
        stopped = [] if k < 10 else [3] if k < 30 else [3, 5]
        failover.set_stopped([i in stopped for i in range(8)])
        got = failover.mix_one(command)
        # the oracle: a plain C++ Mixer on the table this mask calls for
        table = failures[3] if len(stopped) == 1 else tables
        want = mix_commands(table, [command], settings, stopped=stopped)
        assert np.array_equal(got.outputs, want.outputs[0]), k
        assert np.array_equal(got.achieved, want.achieved[0]), k
        assert np.array_equal(got.saturation, want.saturation[0]), k
        if k == 10:  # the very cycle rotor 3 is marked: the failure table, not the healthy
            healthy = mix_commands(tables, [command], settings, stopped=[3])
            assert not np.array_equal(got.outputs, healthy.outputs[0])
    with pytest.raises(ValueError, match="need N = 8 failure tables"):
        _core.FailoverMixer(cpp_mixer(tables), [])
    with pytest.raises(ValueError, match="healthy axes"):
        quad = mixer_tables(load_airframe(AIRFRAMES / "quad_x.toml"))
        _core.FailoverMixer(cpp_mixer(tables), [cpp_mixer(quad)] * 8)


@pytest.mark.parametrize("algorithm", ["px4", "prioritized"])
def test_the_binding_builds_its_mixers_once_and_carries_the_state(algorithm):
    """The FailoverMixer<N, M> is built by the constructor alone (bind_failover.cpp): cycles,
    masks and resets build none, and two objects, one built while another of a different N
    is in use, give the same floats; with a slew rate the state carries across cycles as in
    a plain Mixer on the table the mask selects."""
    airframe = load_airframe(AIRFRAMES / "fx6.toml")
    tables = mixer_tables(airframe)
    failures = failure_tables(airframe, tables)
    quad_airframe = load_airframe(AIRFRAMES / "quad_x.toml")
    quad = mixer_tables(quad_airframe)
    settings = MixerSettings(algorithm=algorithm, slew_rate=4.0)
    rng = np.random.default_rng(5)
    commands = np.column_stack([rng.uniform(-0.5, 0.5, (30, 3)), rng.uniform(0.2, 0.8, 30)])
    before = _core.FailoverMixer._builds()
    first = failover_mixer(tables, failures, settings)
    other = failover_mixer(quad, failure_tables(quad_airframe, quad), settings)
    assert _core.FailoverMixer._builds() == before + 2
    for stopped in ([], [2]):
        mask = [i in stopped for i in range(6)]
        first.reset()
        first.set_stopped(mask)
        got = []
        for command in commands:
            other.mix_one(command, 0.01)  # another N used between the cycles
            got.append(first.mix_one(command, 0.01))
        second = failover_mixer(tables, failures, settings)
        second.set_stopped(mask)
        again = [second.mix_one(c, 0.01) for c in commands]
        table = failures[2] if stopped else tables
        want = mix_commands(table, commands, settings, dt=0.01, stopped=stopped)
        for k, (a, b) in enumerate(zip(got, again, strict=True)):
            assert np.array_equal(a.outputs, b.outputs) and a.flags == b.flags, k
            assert np.array_equal(a.outputs, want.outputs[k]), k
            assert np.array_equal(a.unallocated, want.unallocated[k]), k
        free = mix_commands(table, commands, replace(settings, slew_rate=0.0), 0.01, stopped)
        assert not np.array_equal(want.outputs, free.outputs)  # the slew, so the state, counts
    assert _core.FailoverMixer._builds() == before + 4  # the two `second`s only


@pytest.mark.parametrize("algorithm", ["px4", "clip"])
def test_fx6_motor_stop_with_failure_tables_does_better_than_without(algorithm):
    """fx6's rotor 0 stops at 1 s (scenario motor_stop): with the healthy table px4 sinks
    and tilts (its desaturation still counts the stopped rotor), clip rolls away; with the
    failure table the remaining rotors hold attitude and altitude."""
    base = scenario("motor_stop", AIRFRAMES / "fx6.toml", algorithm)
    short = replace(base, duration=3.0, hold_from=2.0)
    runs = {flag: run_closed_loop(replace(short, failure_tables=flag)) for flag in (False, True)}
    without, with_tables = (metrics(runs[k]) for k in (False, True))
    assert runs[True].status is ExitStatus.COMPLETED
    assert with_tables.attitude_held and not without.attitude_held
    assert with_tables.altitude_loss <= 0.1 < without.altitude_loss
    assert with_tables.roll_pitch_error_peak_deg <= 1.0 < without.roll_pitch_error_peak_deg


def test_mix_and_sim_take_failure_tables_for_the_px4_algorithms_only(tmp_path):
    source, target = tmp_path / "cmds.csv", tmp_path / "out.csv"
    source.write_text("roll,pitch,yaw,thrust\n0.2,-0.1,0.3,0.6\n")
    fx6 = str(AIRFRAMES / "fx6.toml")
    assert main(["mix", fx6, "--algorithm", "px4", "--failure-tables", "--failed", "2",
                 "--input", str(source), "--output", str(target)]) == 0  # fmt: skip
    airframe = load_airframe(fx6)
    tables = mixer_tables(airframe)
    want = mix_commands(failure_tables(airframe, tables)[2], [[0.2, -0.1, 0.3, 0.6]],
                        MixerSettings("px4"), stopped=[2])  # fmt: skip
    got = np.loadtxt(target, delimiter=",", skiprows=1)
    assert np.array_equal(got[:6].astype(np.float32), want.outputs[0])
    for command in (["mix", fx6, "--failure-tables", "--input", str(source), "--output",
                     str(tmp_path / "x.csv")],
                    ["sim", fx6, "--scenario", "motor_stop", "--failure-tables"]):  # fmt: skip
        result = subprocess.run([sys.executable, "-m", "mixer_py", *command],
                                capture_output=True, text=True, timeout=120)  # fmt: skip
        assert result.returncode == 2 and result.stderr.count("\n") == 1
        assert "--failure-tables: for --algorithm clip, px4 or px4-ca" in result.stderr
