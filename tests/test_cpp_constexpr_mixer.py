"""A constexpr Mixer (issue 10: the firmware's Mixer and its tables in flash) is built at
compile time by g++ and clang++ and mixes exactly as one built at run time, thrust model
and idle included (their square roots are taken at compile time); a Mixer that links one
algorithm (Mixer<N, M, Algorithm::Clip>) runs it; and a config naming an algorithm the
Mixer does not link stops the compilation at its MIXER_ENSURE. Program:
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


def compile_program(tmp: Path, cxx: str, extra: list[str]) -> subprocess.CompletedProcess[str]:
    tables = mixer_tables(load_airframe(AIRFRAMES / "fx6.toml"))
    header = tmp / "fx6.hpp"
    header.write_text(cpp_header(tables, "0" * 64, "test"))
    command = [cxx, *FLAGS, *extra, "-include", str(header),
               "-DMIXER_TABLES=mixer_tables::fx6::tables", str(PROGRAM), "-o",
               str(tmp / "constexpr_mixer")]  # fmt: skip
    return subprocess.run(command, capture_output=True, text=True, check=False, timeout=300)


@pytest.mark.parametrize("cxx", ["g++", "clang++"])
def test_a_constexpr_mixer_mixes_as_one_built_at_run_time(cxx, tmp_path):
    if shutil.which(cxx) is None:
        pytest.skip(f"{cxx} not installed")
    built = compile_program(tmp_path, cxx, [])
    assert built.returncode == 0, built.stderr
    out = subprocess.run([tmp_path / "constexpr_mixer"], capture_output=True, text=True,
                         check=True, timeout=60).stdout  # fmt: skip
    assert out.split() == ["0", "0", "0"]


def test_a_config_with_an_unlinked_algorithm_does_not_compile(tmp_path):
    built = compile_program(tmp_path, "g++", ["-DMIXER_BAD_CONFIG"])
    assert built.returncode != 0
    assert "algorithm must be one the Mixer links" in built.stderr
