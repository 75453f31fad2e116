"""The C++ mixer under libFuzzer and the sanitizers.

- cpp/tests/fuzz_mixer.cpp, built with Debian's clang (-fsanitize=fuzzer,address,undefined),
  runs for a bounded time on its corpus (tests/fuzz/corpus/mixer/): any table, config,
  stopped rotors, commands and dt give finite results in range, no sanitizer report;
- the C++ test programs (cpp/tests/*.cpp with a main) are built and run once under ASan and
  UBSan.
tools/bootstrap.sh installs clang when it is missing.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from concurrent.futures import Future
from pathlib import Path

import pytest

import shared_builds
from conftest import AIRFRAMES, REPO
from mixer_py import load_airframe, mixer_tables
from mixer_py.tables import cpp_header

CLANG = shutil.which("clang++") or "clang++"
TESTS = REPO / "cpp" / "tests"
CORPUS = REPO / "tests" / "fuzz" / "corpus" / "mixer"
BASE = ["-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-fno-exceptions",
        "-fno-rtti", "-I", str(REPO / "cpp" / "include"), "-I", "/usr/include/eigen3"]  # fmt: skip
SANITIZE = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-g", "-O0"]
SECONDS = 20  # the libFuzzer time bound (the test's budget is <= 60 s)
ENV = {**os.environ, "ASAN_OPTIONS": "detect_leaks=1:abort_on_error=0",
       "UBSAN_OPTIONS": "print_stacktrace=1:halt_on_error=1"}  # fmt: skip


def test_every_cpp_test_program_is_covered():
    # test_mixer_poison.cpp has no main(): a compile-only unit (tests/test_cpp_mixer_build.py)
    programs = {"test_mixer_no_heap.cpp", "fast_path_equality.cpp", "fuzz_mixer.cpp",
                "constexpr_mixer.cpp"}
    assert {p.name for p in TESTS.glob("*.cpp")} == {*programs, "test_mixer_poison.cpp"}
    assert "int main(" not in (TESTS / "test_mixer_poison.cpp").read_text()


def sanitized_builds(tmp: Path) -> dict[str, Future[shared_builds.Built]]:
    """The test programs built with ASan + UBSan, and the fuzz target, all started."""
    tables = mixer_tables(load_airframe(AIRFRAMES / "octa_x.toml"))  # the README's 8 rotors
    header = tmp / "octa_x_tables.hpp"
    header.write_text(
        cpp_header(tables, "0" * 64, "test") + "\nnamespace t = mixer_tables::octa_x;\n"
    )
    staged = str(shared_builds.stage(header))
    commands = {
        "fuzz_mixer": [CLANG, *BASE, "-O1", "-gline-tables-only",
                       "-fsanitize=fuzzer,address,undefined", "-fno-sanitize-recover=all",
                       str(TESTS / "fuzz_mixer.cpp")],
        "no_heap": [CLANG, *BASE, *SANITIZE, str(TESTS / "test_mixer_no_heap.cpp")],
        "fast_path": [CLANG, *BASE, *SANITIZE, "-include", staged, "-DMIXER_TABLES=t::tables",
                      str(TESTS / "fast_path_equality.cpp")],
        "constexpr": [CLANG, *BASE, *SANITIZE, "-include", staged, "-DMIXER_TABLES=t::tables",
                      str(TESTS / "constexpr_mixer.cpp")],
    }  # fmt: skip
    return {name: shared_builds.start(command, name) for name, command in commands.items()}


def prebuild(names: set[str]) -> None:
    """Start the builds the selected tests will ask for (tests/conftest.py)."""
    if names - {"test_every_cpp_test_program_is_covered"}:
        sanitized_builds(shared_builds.scratch())


@pytest.fixture(scope="module")
def sanitized(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The programs' paths, by name, once all have built."""
    programs = {}
    for name, job in sanitized_builds(tmp_path_factory.mktemp("sanitized")).items():
        built, programs[name] = shared_builds.wait(job)
        assert built.returncode == 0, built.stderr
    return programs


@pytest.mark.parametrize("program", ["no_heap", "fast_path", "constexpr"])
def test_the_cpp_tests_run_clean_under_asan_and_ubsan(sanitized, program):
    result = subprocess.run([str(sanitized[program])], capture_output=True, text=True,
                            check=False, timeout=120, env=ENV)  # fmt: skip
    assert result.returncode == 0, result.stderr[-4000:]
    assert result.stderr == ""  # no sanitizer report of any kind
    if program == "no_heap":
        # every table (5) with every case (10 or more): the whole program ran
        assert result.stdout.count("\ncase ") >= 50 and "\nensure_calls " in result.stdout
    elif program == "constexpr":  # cpp/tests/constexpr_mixer.cpp: no result differs
        # clip, px4, px4-ca mixes; prioritized mixes and tables; what octa_x's set-up built
        assert result.stdout == "0 0 0\n0 0 0 0\nready 1 k 4 start 1\n"
    else:
        assert re.fullmatch(r"8 4 [0-9a-f]{16}\n", result.stdout)


def test_the_mixer_survives_fuzzing(sanitized, tmp_path):
    found = tmp_path / "found"  # new inputs go here, the corpus in the repository stays
    found.mkdir()
    command = [str(sanitized["fuzz_mixer"]), f"-max_total_time={SECONDS}", "-seed=1",
               "-timeout=10", "-rss_limit_mb=2048", "-print_final_stats=1",
               f"-artifact_prefix={tmp_path}/", str(found), str(CORPUS)]  # fmt: skip
    result = subprocess.run(command, capture_output=True, text=True, check=False,
                            timeout=SECONDS + 60, env=ENV)  # fmt: skip
    crashes = [p.name for p in tmp_path.iterdir() if p.name.startswith(("crash-", "timeout-"))]
    assert result.returncode == 0 and not crashes, result.stderr[-4000:]
    runs = int(re.search(r"stat::number_of_executed_units: (\d+)", result.stderr)[1])
    assert runs >= 5_000  # about 1,700 inputs/s here, on the corpus's 64-cycle inputs
    shapes = {path.read_bytes()[0] % 7 for path in CORPUS.iterdir()}
    assert shapes == set(range(7))  # every shape is seeded
