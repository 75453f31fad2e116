"""A constexpr Mixer (issue 10: the firmware's Mixer and its tables in flash) is built at
compile time by g++ and clang++ and mixes exactly as one built at run time, thrust model
and idle included (their square roots are taken at compile time); a Mixer that links one
algorithm (Mixer<N, M, Algorithm::Clip>) runs it; the prioritized one, alone or chosen by
config, holds the same tables byte for byte (null space, crash basis, the closed form's
slabs and bounds) and mixes the same, a stopped rotor included; and a config naming an
algorithm the Mixer does not link stops the compilation at its MIXER_ENSURE. Program:
cpp/tests/constexpr_mixer.cpp."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import AIRFRAMES, REPO
from mixer_py import load_airframe, mixer_tables
from mixer_py.tables import cpp_header

PROGRAM = REPO / "cpp" / "tests" / "constexpr_mixer.cpp"
FLAGS = ["-std=c++17", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-fno-exceptions",
         "-fno-rtti", "-I", str(REPO / "cpp" / "include"), "-isystem",
         "/usr/include/eigen3"]  # fmt: skip


# Per airframe, what its prioritized set-up builds (the last line of the program): the
# closed form's slabs (flat tables, up to 8 rotors), the null space's dimension and the
# crash basis, so that each part the comparison covers is known to be non-trivial.
BUILT = {"quad_x": "ready 1 k 0 start 1", "fx6": "ready 1 k 2 start 1",
         "octa_x": "ready 1 k 4 start 1", "nfx6": "ready 0 k 0 start 1"}  # fmt: skip


def compile_program(
    tmp: Path, cxx: str, extra: list[str], name: str = "fx6"
) -> subprocess.CompletedProcess[str]:
    tables = mixer_tables(load_airframe(AIRFRAMES / f"{name}.toml"))
    header = tmp / f"{name}.hpp"
    header.write_text(cpp_header(tables, "0" * 64, "test"))
    command = [cxx, *FLAGS, *extra, "-include", str(header),
               f"-DMIXER_TABLES=mixer_tables::{name}::tables", str(PROGRAM), "-o",
               str(tmp / "constexpr_mixer")]  # fmt: skip
    return subprocess.run(command, capture_output=True, text=True, check=False, timeout=300)


@pytest.mark.parametrize("name", list(BUILT))
@pytest.mark.parametrize("cxx", ["g++", "clang++"])
def test_a_constexpr_mixer_mixes_as_one_built_at_run_time(cxx, name, tmp_path):
    if shutil.which(cxx) is None:
        pytest.skip(f"{cxx} not installed")
    built = compile_program(tmp_path, cxx, [], name)
    assert built.returncode == 0, built.stderr
    out = subprocess.run([tmp_path / "constexpr_mixer"], capture_output=True, text=True,
                         check=True, timeout=60).stdout  # fmt: skip
    lines = out.splitlines()
    assert lines[0].split() == ["0", "0", "0"]  # px4, clip, px4-ca: mixes that differ
    assert lines[1].split() == ["0", "0", "0", "0"]  # prioritized: mixes, then tables
    assert lines[2] == BUILT[name]


def test_a_config_with_an_unlinked_algorithm_does_not_compile(tmp_path):
    built = compile_program(tmp_path, "g++", ["-DMIXER_BAD_CONFIG"])
    assert built.returncode != 0
    assert "algorithm must be one the Mixer links" in built.stderr
