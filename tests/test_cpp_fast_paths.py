"""The SIMD fast path equals the portable code it stands for (docs/layout.md: fast paths in
their own header next to the portable code they must equal).

cpp/tests/fast_path_equality.cpp hashes every result of 20,000 clip cycles on a generated
table. Built with __SSE2__ (Mixer::mix takes clip_cycle_sse2 for 4-axis tables of any rotor
count, with inert padding motors up to a multiple of 4), without it (a Cortex-M's paths:
clip_cycle_scalar.hpp for clip, section 5 in one unrolled pass, finish_scalar.hpp, for the
others) and with MIXER_PORTABLE_ONLY (the portable steps only), the hashes must be equal; and
a fault planted in a fast path must change the hash, so the fast path really ran.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

import shared_builds
from conftest import AIRFRAMES, REPO
from mixer_py import load_airframe, mixer_tables
from mixer_py.tables import cpp_header

INCLUDE = REPO / "cpp" / "include"
PROGRAM = REPO / "cpp" / "tests" / "fast_path_equality.cpp"
CXX = shutil.which("g++") or "g++"
FLAGS = ["-std=c++17", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-fno-exceptions",
         "-fno-rtti", "-I", "/usr/include/eigen3"]  # fmt: skip
SCALAR = ["-U__SSE2__", "-DEIGEN_DONT_VECTORIZE"]  # the macro gone: a Cortex-M's paths
PORTABLE = [*SCALAR, "-DMIXER_PORTABLE_ONLY"]  # no fast path at all
ROTORS = (4, 6, 8, 12, 16)
# (header, text there exactly once, the fault that replaces it)
SSE2_FAULT = ("clip_cycle_sse2.hpp", "_mm_min_ps(_mm_max_ps(sum,", "_mm_max_ps(_mm_max_ps(sum,")
SCALAR_FAULT = ("clip_cycle_scalar.hpp", "clamp_value(sum, bounds[i][0], bounds[i][1])",
                "clamp_value(sum, bounds[i][0], bounds[i][0])")  # fmt: skip


def ring_airframe(path: Path, rotors: int) -> Path:
    """A flat ring of `rotors` rotors with alternating spins (12 and 16 have no file)."""
    entries = "\n".join(
        f'[[rotors]]\nname = "r{i}"\nchi = {360.0 * i / rotors}\nl = 0.4\n'
        f'spin = "{"CW" if i % 2 else "CCW"}"\n'
        for i in range(rotors)
    )
    path.write_text(
        f'name = "ring{rotors}"\n[body]\nmass = 3.0\nIxx = 0.1\nIyy = 0.1\nIzz = 0.2\n'
        f"[propulsion]\nk_f = 8.5e-6\nk_tau = 1.4e-7\nomega_max = 900.0\n\n{entries}"
    )
    return path


def command(header: Path, include: Path, extra: list[str]) -> list[str]:
    """The build of the program on `header` (staged: equal headers share one build)."""
    tables = f"-DMIXER_TABLES={header.stem}_ns::tables"
    staged = shared_builds.stage(header)
    folder = include if include == INCLUDE else shared_builds.stage(include)
    return [CXX, *FLAGS, *extra, "-I", str(folder), "-include", str(staged), tables,
            str(PROGRAM)]  # fmt: skip


def build_and_run(header: Path, include: Path, extra: list[str]) -> str:
    built, exe = shared_builds.build(command(header, include, extra), "fast_path", timeout=180)
    assert built.returncode == 0, built.stderr
    return subprocess.run([exe], capture_output=True, text=True, check=True, timeout=60).stdout


def generated_header(tmp: Path, airframe_path: Path) -> Path:
    tables = mixer_tables(load_airframe(airframe_path))
    text = cpp_header(tables, "0" * 64, "test")
    name = tables.airframe
    header = tmp / f"{name}.hpp"
    header.write_text(text + f"\nnamespace {name}_ns = mixer_tables::{name};\n")
    return header


def rotor_header(tmp: Path, n: int) -> Path:
    source = {4: AIRFRAMES / "quad_x.toml", 8: AIRFRAMES / "octa_x.toml"}.get(n)
    path = source if source else ring_airframe(tmp / f"ring{n}.toml", n)
    return generated_header(tmp, path)


@pytest.fixture(params=ROTORS, ids=lambda n: f"{n}_rotors")
def header(request, tmp_path) -> Path:
    return rotor_header(tmp_path, request.param)


def prebuild(names: set[str]) -> None:
    """Start the builds the selected tests will ask for (tests/conftest.py)."""
    for n in ROTORS:
        if f"test_sse2_cycle_equals_the_portable_cycle[{n}_rotors]" in names:
            header = rotor_header(shared_builds.scratch(), n)
            scalar = [SCALAR] if header.stem in ("ring6", "octa_x") else []
            for extra in ([], PORTABLE, *scalar):
                shared_builds.start(command(header, INCLUDE, extra), "fast_path", timeout=180)
    for test, fault, builds in (
        ("test_a_fault_in_the_fast_path_changes_the_hash", SSE2_FAULT,
         [(False, []), (True, []), (True, PORTABLE)]),
        ("test_a_fault_in_the_scalar_clip_cycle_changes_the_hash", SCALAR_FAULT,
         [(False, SCALAR), (True, SCALAR), (True, [])]),
    ):  # fmt: skip
        if test in names:
            tmp = shared_builds.scratch()
            header = generated_header(tmp, AIRFRAMES / "octa_x.toml")
            faulty = planted(tmp, *fault)
            for is_planted, extra in builds:
                include = faulty if is_planted else INCLUDE
                shared_builds.start(command(header, include, extra), "fast_path", timeout=180)


def test_sse2_cycle_equals_the_portable_cycle(header, tmp_path):
    fast = build_and_run(header, INCLUDE, [])
    portable = build_and_run(header, INCLUDE, PORTABLE)
    assert fast.split()[1] == "4" and fast == portable
    if header.stem in ("ring6", "octa_x"):  # the Cortex-M cycle, odd and even pair counts
        assert build_and_run(header, INCLUDE, SCALAR) == portable


def planted(tmp_path, name, text, fault):
    """A copy of the headers with `text` (there exactly once) in mixer/<name> replaced by
    `fault`: its include folder."""
    faulty = tmp_path / "include"
    shutil.copytree(INCLUDE, faulty)
    path = faulty / "mixer" / name
    source = path.read_text()
    assert source.count(text) == 1
    path.write_text(source.replace(text, fault))
    return faulty


def test_a_fault_in_the_fast_path_changes_the_hash(tmp_path):
    header = generated_header(tmp_path, AIRFRAMES / "octa_x.toml")
    faulty = planted(tmp_path, *SSE2_FAULT)
    good = build_and_run(header, INCLUDE, [])
    bad = build_and_run(header, faulty, [])
    portable_planted = build_and_run(header, faulty, PORTABLE)
    assert bad != good
    assert portable_planted == good  # the portable build never runs the fast path


def test_a_fault_in_the_scalar_clip_cycle_changes_the_hash(tmp_path):
    # The Cortex-M clip cycle (clip_cycle_scalar.hpp) is what a build without __SSE2__ runs
    # for clip: a fault planted in it shows in that build's hash and in no other.
    header = generated_header(tmp_path, AIRFRAMES / "octa_x.toml")
    faulty = planted(tmp_path, *SCALAR_FAULT)
    good = build_and_run(header, INCLUDE, SCALAR)
    bad = build_and_run(header, faulty, SCALAR)
    assert bad != good
    assert build_and_run(header, faulty, []) == good
