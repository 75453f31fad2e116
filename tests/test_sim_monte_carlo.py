"""Monte-Carlo runs (sim/monte_carlo.py, monte_carlo_summary.py, variation.py): the draws
stay within their stated bounds and depend on (seed, index) only, the plant variation and
the sensor noise do what they say, and the summary's percentiles are numpy's."""

from __future__ import annotations

import math
from dataclasses import asdict, replace

import numpy as np
import pytest

from conftest import AIRFRAMES
from mixer_py import load_airframe
from mixer_py.sim import monte_carlo
from mixer_py.sim.loop import run_closed_loop
from mixer_py.sim.monte_carlo import BOUNDS, draw, run_batch
from mixer_py.sim.monte_carlo_summary import PERCENTILES, summary
from mixer_py.sim.scenarios import scenario
from mixer_py.sim.variation import PlantVariation, SensorNoise
from mixer_py.sim.vehicle import VehicleModel

FX6 = str(AIRFRAMES / "fx6.toml")


def short(name: str = "roll_step"):
    """A quick scenario: 1.2 s at 250 Hz (the roll step comes at 0.5 s)."""
    return replace(scenario(name, FX6, rate=250.0), duration=1.2)


def test_every_draw_is_within_its_stated_bounds_and_covers_them():
    samples = [draw(3, i) for i in range(300)]
    columns = {"mass": [s.mass for s in samples], "drag": [s.drag for s in samples],
               "rotor_aero": [s.rotor_aero for s in samples],
               "inertia": [v for s in samples for v in s.inertia],
               "wind_speed": [s.wind_speed for s in samples],
               "wind_heading": [s.wind_heading for s in samples],
               "turbulence": [s.turbulence for s in samples]}  # fmt: skip
    assert set(columns) == set(BOUNDS)
    for name, found in columns.items():
        low, high, span = BOUNDS[name].low, BOUNDS[name].high, BOUNDS[name].high - BOUNDS[name].low
        assert low <= min(found) < low + 0.05 * span, name
        assert high - 0.05 * span < max(found) <= high, name
    assert len({s.noise_seed for s in samples}) == len(samples)
    assert len({s.turbulence_seed for s in samples}) == len(samples)


def test_a_draw_depends_on_the_seed_and_the_index_only():
    assert draw(5, 17) == draw(5, 17)
    assert draw(5, 17) != draw(5, 18)
    assert draw(5, 17) != draw(6, 17)
    assert draw(0, 1) != draw(1, 0)  # (seed, index) is not a sum


def test_a_neutral_variation_flies_exactly_the_nominal_run():
    chosen = short()
    nominal, neutral = run_closed_loop(chosen), run_closed_loop(chosen, None, PlantVariation())
    assert np.array_equal(nominal.position, neutral.position)
    assert np.array_equal(nominal.quaternion, neutral.quaternion)
    noisy = run_closed_loop(chosen, None, PlantVariation(noise=SensorNoise(attitude=0.01)))
    assert not np.array_equal(nominal.quaternion, noisy.quaternion)
    heavy = run_closed_loop(chosen, None, PlantVariation(mass=1.1))
    assert heavy.position[-1, 2] < nominal.position[-1, 2] - 1e-3  # unknown mass: it sinks


def test_the_plant_variation_scales_what_it_names():
    model = VehicleModel.from_airframe(load_airframe(FX6))
    assert model.aerodynamics is not None
    varied = PlantVariation(1.1, (0.8, 1.0, 1.2), 0.5, 1.5).apply(model)
    assert varied.mass == model.mass * 1.1
    root = np.sqrt([0.8, 1.0, 1.2])
    assert np.allclose(varied.inertia, model.inertia * np.outer(root, root), rtol=0, atol=0)
    assert np.allclose(varied.inertia @ varied.inertia_inv, np.eye(3), atol=1e-12)
    assert varied.aerodynamics is not None
    assert np.array_equal(varied.aerodynamics.parasitic_drag,
                          model.aerodynamics.parasitic_drag * 0.5)  # fmt: skip
    for key in ("k_d", "k_z", "k_h", "k_flap"):
        assert np.array_equal(getattr(varied.aerodynamics, key),
                              getattr(model.aerodynamics, key) * 1.5)  # fmt: skip
    assert np.array_equal(varied.B_wrench_u, model.B_wrench_u)  # the rotors are the same
    for bad in (PlantVariation(mass=0.0), PlantVariation(inertia=(1.0, math.nan, 1.0))):
        with pytest.raises(ValueError, match="finite and > 0"):
            bad.apply(model)


def test_the_sensor_noise_has_its_stated_deviations_and_seed():
    noise = SensorNoise(position=0.02, velocity=0.05, attitude=0.004, rate=0.01, seed=9)
    series = noise.series(40_000)
    assert series.shape == (40_000, 13)
    expected = np.repeat([0.02, 0.05, 0.002, 0.01], [3, 3, 4, 3])
    assert np.allclose(series.std(axis=0), expected, rtol=0.02)
    assert np.allclose(series.mean(axis=0), 0.0, atol=4 * expected / math.sqrt(40_000))
    assert np.array_equal(series, noise.series(40_000))
    assert not np.array_equal(series, replace(noise, seed=10).series(40_000))


def test_the_summary_is_numpys_percentiles_and_the_boolean_counts():
    runs = run_batch(short(), 4, seed=2, jobs=1)
    report = summary(runs)
    assert [r["index"] for r in runs] == [0, 1, 2, 3]
    for key, found in report["percentiles"].items():
        per_run = [r["metrics"][key] for r in runs if r["metrics"][key] is not None]
        expected = np.percentile(per_run, PERCENTILES)
        assert [found[f"p{p}"] for p in PERCENTILES] == expected.tolist(), key
        assert found["runs"] == len(per_run)
    assert {"attitude_held", "departed", "altitude_held"} <= set(report["counts"])
    for key, count in report["counts"].items():
        assert count["runs"] == sum(bool(r["metrics"][key]) for r in runs)
        assert count["share"] == count["runs"] / 4
    assert sum(report["status"].values()) == 4
    assert len({r["metrics"]["max_tilt_deg"] for r in runs}) == 4  # the runs really differ


def test_the_runs_are_the_same_on_one_or_two_processes(monkeypatch):
    monkeypatch.setattr(monte_carlo.os, "cpu_count", lambda: 2)  # a pool even on one core
    serial = run_batch(short("hover"), 3, seed=11, jobs=1)
    parallel = run_batch(short("hover"), 3, seed=11, jobs=2)
    assert parallel == serial
    assert run_batch(short("hover"), 3, seed=12, jobs=1) != serial
    assert [r["parameters"] for r in serial] == [asdict(draw(11, i)) for i in range(3)]


def test_bad_counts_and_seeds_are_refused():
    for runs, seed in ((0, 1), (-3, 1), (monte_carlo.MAX_RUNS + 1, 1), (2, -1)):
        with pytest.raises(ValueError, match="runs and a seed >= 0"):
            run_batch(short(), runs, seed)
