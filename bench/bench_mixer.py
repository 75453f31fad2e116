"""Benchmark of the C++ mixer: median ns per mix (bench/bench_mixer_cpp.cpp, built here with
g++ -O2, portable: no -march) for clip and px4 on PX4's quad_x and a flat octorotor; px4
airmode 1 and prioritized on the repository's airframes (tables from `mixer-py generate`),
with the slowest command's ns per mix and the prioritized / px4 ratio; and batch mixes per
second through the pybind11 binding (clip, octorotor, K = 1,000,000), against numpy (one
thread) computing the same outputs, achieved and saturation signs in the same run (target,
issue 10: mix_batch >= 2x numpy).

    python3 bench/bench_mixer.py [--cxx g++] [--k 1000000]

Targets on the 2-core reference machine: clip <= 10 ns and px4 <= 80 ns per mix on the
octorotor; clip <= 1.2 ns per rotor on flat rings of 4, 6, 8, 12 and 16 rotors, and px4 on
6 no slower per rotor than on 8; >= 5 million mixes/s through Python; prioritized (issue 9)
<= px4 airmode 1 on quad_x, hex_x, fx6 and octa_x, and median <= 1 us, worst <= 5 us on nfx6 and
the reversible frame.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from mixer_py import load_airframe, mixer_tables
from mixer_py.mixer import MixerSettings, cpp_mixer
from mixer_py.tables import MixerTables, generate_file

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "bench" / "bench_mixer_cpp.cpp"
# -DNDEBUG as in any release build (CMake's Release): it only removes Eigen's debug asserts.
CXXFLAGS = ["-std=c++17", "-O2", "-DNDEBUG", "-Wall", "-Wextra", "-Werror"]


AIRFRAMES = ("quad_x", "hex_x", "fx6", "octa_x", "nfx6", "reversible_quad")  # prioritized vs px4
# numpy on one thread (its BLAS reads these when it is loaded: main() re-executes with them)
ONE_THREAD = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def airframe_headers(folder: Path) -> list[str]:
    """The generated tables of each airframe in AIRFRAMES that exists, and one header
    including them all with the list MIXER_BENCH_AIRFRAMES; the compiler flags for it."""
    names = [n for n in AIRFRAMES if (ROOT / "airframes" / f"{n}.toml").exists()]
    for name in names:
        generate_file(ROOT / "airframes" / f"{name}.toml", folder / f"{name}.hpp", "cpp")
    lines = [f'#include "{name}.hpp"' for name in names]
    lines.append("#define MIXER_BENCH_AIRFRAMES(X) " + " ".join(f"X({n})" for n in names))
    (folder / "bench_airframes.hpp").write_text("\n".join(lines) + "\n")
    return ["-I", str(folder), '-DMIXER_BENCH_AIRFRAMES_HEADER="bench_airframes.hpp"']


def run_cpp(cxx: str) -> list[tuple[str, str, int, float, float, float]]:
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "bench_mixer_cpp"
        include = ["-I", str(ROOT / "cpp" / "include"), "-I", "/usr/include/eigen3"]
        include += airframe_headers(Path(tmp))
        subprocess.run([cxx, *CXXFLAGS, *include, str(SOURCE), "-o", str(exe)], check=True)
        out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
    rows = []
    for line in out.splitlines():
        table, algorithm, airmode, ns, worst, saturated = line.split()
        rows.append((table, algorithm, int(airmode), float(ns), float(worst), float(saturated)))
    return rows


def rate(k: int, run: Callable[[], object], repeats: int = 7) -> float:
    """Median mixes per second of `run` (k mixes per call), in this process's CPU time: both
    sides run on one thread, so it is their wall time on an idle machine, and other load
    on a shared one does not skew the ratio."""
    times = []
    for _ in range(repeats):
        start = time.process_time()
        run()
        times.append(time.process_time() - start)
    return k / statistics.median(times)


def numpy_clip(tables: MixerTables) -> Callable[[np.ndarray], tuple[np.ndarray, ...]]:
    """What mix_batch computes for clip on finite commands (docs/mixer.md sections 2-5),
    in float32 numpy: outputs, achieved and saturation signs."""
    mix, effectiveness = tables.mix.T.astype(np.float32), tables.effectiveness.T.astype(np.float32)
    lo, hi = tables.output_min.astype(np.float32), tables.output_max.astype(np.float32)
    low = np.array([0.0 if a == "thrust" else -1.0 for a in tables.axes], dtype=np.float32)
    tol = np.float32(1e-5)  # kSaturationTolerance

    def run(commands: np.ndarray) -> tuple[np.ndarray, ...]:
        outputs = np.clip(np.clip(commands, low, np.float32(1.0)) @ mix, lo, hi)
        achieved = outputs @ effectiveness
        above = (commands > achieved + tol).view(np.int8)
        return outputs, achieved, above - (commands < achieved - tol).view(np.int8)

    return run


def python_batch(name: str, k: int) -> tuple[float, float, float]:
    """Mixes per second of mix_batch (clip) for float32 and float64 commands, and of
    numpy_clip on the float32 ones, on airframes/<name>.toml (the product's own path:
    airframe -> tables -> mixer); numpy's results are checked against the binding's."""
    tables = mixer_tables(load_airframe(ROOT / "airframes" / f"{name}.toml"))
    mixer = cpp_mixer(tables, MixerSettings("clip"))
    rng = np.random.default_rng(0)
    commands = rng.uniform(-0.6, 0.6, size=(k, len(tables.axes)))
    commands[:, tables.axes.index("thrust")] = rng.uniform(0.1, 0.9, size=k)
    f32 = commands.astype(np.float32)
    numpy_mix = numpy_clip(tables)
    got, expected = mixer.mix_batch(f32), numpy_mix(f32)
    assert np.abs(got.outputs - expected[0]).max() <= 1e-6
    assert np.abs(got.achieved - expected[1]).max() <= 1e-5
    assert np.mean(got.saturation != expected[2]) < 1e-3  # only at the 1e-5 threshold
    return (rate(k, lambda: mixer.mix_batch(f32)), rate(k, lambda: mixer.mix_batch(commands)),
            rate(k, lambda: numpy_mix(f32)))  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cxx", default="g++")
    parser.add_argument("--k", type=int, default=1_000_000)
    args = parser.parse_args()
    if any(os.environ.get(name) != value for name, value in ONE_THREAD.items()):
        os.execve(sys.executable, [sys.executable, *sys.argv], {**os.environ, **ONE_THREAD})
    print(f"C++ ({' '.join(CXXFLAGS)}), median of 21 x 200,000 mixes, varied commands;")
    print("worst: the slowest of the 1,024 commands (each mixed 32 times, fastest of 9)")
    print(f"{'table':16} {'algorithm':12} {'airmode':>7} {'ns/mix':>8} {'worst':>8} "
          f"{'saturated':>10}")  # fmt: skip
    rows = run_cpp(args.cxx)
    for table, algorithm, airmode, ns, worst, saturated in rows:
        print(f"{table:16} {algorithm:12} {airmode:>7} {ns:8.1f} {worst:8.1f} {saturated:10.0%}")
    rings = [r for r in rows if r[0].startswith("ring")]
    print("ns per rotor (flat rings; targets: clip <= 1.2 for every N, px4 on 6 rotors <= 8):")
    for table, algorithm, airmode, ns, _, _ in rings:
        rotors = int(table.removeprefix("ring"))
        print(f"  {table:8} {algorithm:5} {airmode}  {ns / rotors:6.2f}")
    px4 = {r[0]: r for r in rows if r[1] == "px4" and r[2] == 1}
    print("prioritized / px4 airmode 1 (median, worst):")
    for table, algorithm, _, ns, worst, _ in rows:
        if algorithm == "prioritized":
            print(f"  {table:16} {ns / px4[table][3]:5.2f}  {worst / px4[table][4]:5.2f}")
    print(f"Python mix_batch, clip, K = {args.k:,}, million mixes/s (median of 7), float32 and")
    print("float64 commands; numpy (one thread, float32) computing the same outputs, achieved")
    print("and saturation signs; ratio = mix_batch float32 / numpy (target >= 2):")
    print(f"  {'airframe':10} {'float32':>8} {'float64':>8} {'numpy':>8} {'ratio':>6}")
    for name in ("octa_x", "quad_x", "fx6"):
        f32, f64, numpy_rate = python_batch(name, args.k)
        print(f"  {name:10} {f32 / 1e6:8.2f} {f64 / 1e6:8.2f} {numpy_rate / 1e6:8.2f} "
              f"{f32 / numpy_rate:6.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
