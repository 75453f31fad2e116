"""Monte-Carlo runs of a closed-loop scenario: the plant, the wind and the sensors drawn
within stated bounds (BOUNDS; table and reasons: docs/simulation.md, "Monte-Carlo runs"),
the runs spread over processes, and the metrics summarised (monte_carlo_summary.py).

Run i draws everything from its own generator, seeded by (seed, i) through numpy's
SeedSequence, so a run's result depends on the seed and its index only: the same seed
gives the same runs, in the same order, whatever the number of processes. The controller
keeps the airframe's nominal mass, inertia and coefficients (variation.py).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

from .loop import run_closed_loop
from .metrics import flown, metrics
from .scenarios import Scenario
from .variation import PlantVariation, SensorNoise
from .wind import TURBULENCE_LEVELS, Turbulence, Wind

MAX_RUNS = 100_000


@dataclass(frozen=True)
class Bound:
    """A sampled parameter: uniform in [low, high] (unit), and why those bounds."""

    low: float
    high: float
    unit: str
    why: str


BOUNDS = {
    "mass": Bound(0.9, 1.1, "x nominal", "battery, payload and build spread (+-10 %)"),
    "inertia": Bound(0.8, 1.2, "x nominal, each principal axis",
                     "CAD or pendulum estimates are seldom better than +-20 %"),
    "drag": Bound(0.5, 1.5, "x nominal c_Dx, c_Dy, c_Dz",
                  "parasitic drag is estimated, not measured (rotorpy's values, scaled)"),
    "rotor_aero": Bound(0.5, 1.5, "x nominal k_d, k_z, k_h, k_flap",
                        "rotor coefficients identified on another vehicle"),
    "wind_speed": Bound(0.0, 3.0, "m/s, horizontal, added to the scenario's steady wind",
                        "calm to a gentle breeze near the ground (Beaufort 0-2)"),
    "wind_heading": Bound(0.0, 360.0, "deg from +x towards +y", "any direction"),
    "turbulence": Bound(0.0, TURBULENCE_LEVELS["LIGHT"], "m/s W20 (Dryden)",
                        "none to light turbulence; a scenario's own intensity is kept"),
}  # fmt: skip
# Zero-mean Gaussian sensor noise (standard deviations), drawn every control cycle.
NOISE = SensorNoise(position=0.02, velocity=0.02, attitude=math.radians(0.2), rate=0.005)


@dataclass(frozen=True)
class Sample:
    """One run's draw: factors and wind as BOUNDS names them; seeds of its turbulence
    and sensor noise."""

    mass: float
    inertia: tuple[float, float, float]
    drag: float
    rotor_aero: float
    wind_speed: float
    wind_heading: float
    turbulence: float
    turbulence_seed: int
    noise_seed: int

    def variation(self) -> PlantVariation:
        return PlantVariation(self.mass, self.inertia, self.drag, self.rotor_aero,
                              replace(NOISE, seed=self.noise_seed))  # fmt: skip

    def wind(self, scenario: Scenario) -> Wind:
        """The scenario's wind with this draw's steady part added and its turbulence."""
        heading = math.radians(self.wind_heading)
        sx, sy, sz = scenario.wind.steady
        steady = (sx + self.wind_speed * math.cos(heading),
                  sy + self.wind_speed * math.sin(heading), sz)  # fmt: skip
        own = scenario.wind.turbulence
        if own is not None:
            return Wind(steady, replace(own, seed=self.turbulence_seed))
        if self.turbulence > 0.0:
            return Wind(steady, Turbulence(self.turbulence, self.turbulence_seed))
        return Wind(steady)


def run_seed(seed: int, index: int) -> np.random.SeedSequence:
    """The seed of run `index` (>= 0) of a batch seeded `seed` (>= 0)."""
    return np.random.SeedSequence([seed, index])


def draw(seed: int, index: int) -> Sample:
    """Run `index`'s parameters: uniform within BOUNDS, from run_seed(seed, index)."""
    rng = np.random.default_rng(run_seed(seed, index))

    def uniform(name: str, size: int | None = None) -> Any:
        return rng.uniform(BOUNDS[name].low, BOUNDS[name].high, size)

    inertia = uniform("inertia", 3).tolist()
    values = [float(uniform(n)) for n in ("mass", "drag", "rotor_aero", "wind_speed",
                                          "wind_heading", "turbulence")]  # fmt: skip
    turbulence_seed, noise_seed = (int(s) for s in rng.integers(0, 2**31, 2))
    mass, drag, rotor_aero, speed, heading, turbulence = values
    return Sample(mass, (inertia[0], inertia[1], inertia[2]), drag, rotor_aero, speed, heading,
                  turbulence, turbulence_seed, noise_seed)  # fmt: skip


def run_sample(scenario: Scenario, sample: Sample, efficiency: float | None) -> dict[str, Any]:
    """One run: its parameters, how it ended, its metrics (metrics.Metrics as a dict)."""
    result = run_closed_loop(replace(scenario, wind=sample.wind(scenario)), None,
                             sample.variation())  # fmt: skip
    return {"parameters": asdict(sample), "status": result.status.name, "flown": flown(result),
            "metrics": asdict(metrics(result, efficiency))}  # fmt: skip


def worker_count(runs: int, jobs: int | None) -> int:
    """At most one process per run, never more than the machine's cores."""
    cores = os.cpu_count() or 1
    return max(1, min(runs, cores, jobs if jobs is not None else cores))


def run_batch(
    scenario: Scenario,
    runs: int,
    seed: int,
    jobs: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    efficiency: float | None = None,
) -> list[dict[str, Any]]:
    """`runs` runs of the scenario in index order (run_sample's dicts, each with its
    "index"); in this process for one worker, else on a process pool. ValueError for a
    count outside 1-MAX_RUNS or a negative seed."""
    if not 1 <= runs <= MAX_RUNS or seed < 0:
        raise ValueError(f"want 1-{MAX_RUNS} runs and a seed >= 0, got {runs} and {seed}")
    samples = [draw(seed, i) for i in range(runs)]
    workers = worker_count(runs, jobs)
    done: list[dict[str, Any] | None] = [None] * runs
    if workers == 1:
        for i, sample in enumerate(samples):
            done[i] = run_sample(scenario, sample, efficiency)
            if progress is not None:
                progress(i + 1, runs)
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(run_sample, scenario, s, efficiency): i
                       for i, s in enumerate(samples)}  # fmt: skip
            for count, future in enumerate(as_completed(futures), start=1):
                done[futures[future]] = future.result()
                if progress is not None:
                    progress(count, runs)
    return [{"index": i, **run} for i, run in enumerate(_present(done))]


def _present(runs: Sequence[dict[str, Any] | None]) -> list[dict[str, Any]]:
    return [run for run in runs if run is not None]
