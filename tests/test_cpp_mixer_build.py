"""Build-flag tests of the header-only C++ mixer (cpp/include/mixer).

Each header compiles on its own with the strict flags; a float-only translation unit
(cpp/tests/test_mixer_poison.cpp) builds with the C float functions poisoned and
-Wdouble-promotion -Werror, and its object file references no heap, exception, I/O or
double-precision math symbol.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

import shared_builds

ROOT = Path(__file__).resolve().parents[1]
INCLUDE = ROOT / "cpp" / "include"
EIGEN = Path("/usr/include/eigen3")
STRICT = [
    "-std=c++17",
    "-Wall",
    "-Wextra",
    "-Wpedantic",
    "-Werror",
    "-Wdouble-promotion",
    "-fno-exceptions",
    "-fno-rtti",
]
HEADERS = sorted(p.name for p in (INCLUDE / "mixer").glob("*.hpp"))
POISON_TU = ROOT / "cpp" / "tests" / "test_mixer_poison.cpp"
CXX = shutil.which("g++") or "g++"

# Symbols the mixer must never reference: heap, exceptions, RTTI, I/O, double math.
HEAP = {"_Znwm", "_Znam", "_ZnwmRKSt9nothrow_t", "malloc", "calloc", "realloc", "free"}
EXCEPTIONS_RTTI = {"__cxa_allocate_exception", "__cxa_throw", "__dynamic_cast"}
IO = {"printf", "puts", "fwrite", "fputs", "fprintf"}
DOUBLE_MATH = {"sqrt", "fabs", "sin", "cos", "tan", "atan2", "exp", "log", "pow", "floor"}
DOUBLE_MATH |= {"ceil", "fmod", "fmin", "fmax", "hypot", "round"}
FORBIDDEN = HEAP | EXCEPTIONS_RTTI | IO | DOUBLE_MATH
POISON = ("-Wconversion", "-Wshadow", "-O2", "-c", POISON_TU)
GUARDS = {"MIXER_SELFTEST_POISON": "poisoned", "MIXER_SELFTEST_PROMOTION": "double-promotion"}
LEVELS_TESTED = ["-O1", "-O3", "-Os"]
# every algorithm's Mixer instantiated, for the other optimization levels
LEVELS = (
    '#include "mixer/mixer.hpp"\n'
    "template <int N, int M>\n"
    "float mix_once(const mixer::MixerTables<N, M>& tables, mixer::Algorithm algorithm) {\n"
    "  mixer::MixerConfig config;\n"
    "  config.algorithm = algorithm;\n"
    "  mixer::Mixer<N, M> mixer(tables, config);\n"
    "  mixer::MixerState<N> state{};\n"
    "  mixer::MixResult<N, M> result;\n"
    "  float command[M] = {};\n"
    "  mixer.mix(state, command, 0.004f, result);\n"
    "  return result.outputs[0];\n"
    "}\n"
    "template float mix_once(const mixer::MixerTables<5, 4>&, mixer::Algorithm);\n"
    "template float mix_once(const mixer::MixerTables<8, 4>&, mixer::Algorithm);\n"
    "template float mix_once(const mixer::MixerTables<6, 6>&, mixer::Algorithm);\n"
    "template float mix_once(const mixer::MixerTables<13, 6>&, mixer::Algorithm);\n"
)


def command(*args: str | Path) -> list[str]:
    return [CXX, *STRICT, "-I", str(INCLUDE), "-I", str(EIGEN), *map(str, args)]


def compile_cxx(*args: str | Path, output: str | None = None) -> shared_builds.Built:
    """The compiler's result (and the object file's path, when output names it)."""
    return shared_builds.build(command(*args), output)


def standalone_source(tmp: Path, header: str) -> Path:
    source = tmp / f"only_{header.removesuffix('.hpp')}" / "only.cpp"
    source.parent.mkdir(parents=True, exist_ok=True)
    source.write_text(f'#include "mixer/{header}"\n#include "mixer/{header}"\n')
    return shared_builds.stage(source)


def levels_source(tmp: Path) -> Path:
    source = tmp / "levels.cpp"
    source.write_text(LEVELS)
    return shared_builds.stage(source)


def prebuild(names: set[str]) -> None:
    """Start the compiles the selected tests will ask for (tests/conftest.py), the slowest
    first."""
    tmp = shared_builds.scratch()
    if "test_float_only_unit_builds_and_links_nothing_forbidden" in names:
        shared_builds.start(command(*POISON), "poison.o")
    for level in LEVELS_TESTED:
        if f"test_every_algorithm_builds_with_werror_at_other_levels[{level}]" in names:
            shared_builds.start(command(level, "-c", levels_source(tmp)), "levels.o")
    for define in GUARDS:
        if f"test_guards_reject_offending_code[{define}-{GUARDS[define]}]" in names:
            shared_builds.start(command(f"-D{define}", "-fsyntax-only", POISON_TU), None)
    for header in HEADERS:
        if f"test_header_compiles_standalone[{header}]" in names:
            shared_builds.start(command("-fsyntax-only", standalone_source(tmp, header)), None)


@pytest.mark.parametrize("header", HEADERS)
def test_header_compiles_standalone(header: str, tmp_path: Path) -> None:
    source = standalone_source(tmp_path, header)
    result, _ = compile_cxx("-fsyntax-only", source)
    assert result.returncode == 0, result.stderr


def test_umbrella_includes_every_header() -> None:
    umbrella = (INCLUDE / "mixer" / "mixer.hpp").read_text()
    missing = [h for h in HEADERS if h != "mixer.hpp" and f'"mixer/{h}"' not in umbrella]
    assert missing == []


def test_float_only_unit_builds_and_links_nothing_forbidden(tmp_path: Path) -> None:
    result, obj = compile_cxx(*POISON, output="poison.o")
    assert result.returncode == 0, result.stderr
    nm = subprocess.run(["nm", "-u", str(obj)], capture_output=True, text=True, check=True)
    undefined = {line.split()[-1] for line in nm.stdout.splitlines() if line.strip()}
    assert undefined & FORBIDDEN == set()
    assert not any(name.startswith(("_Znw", "_Zna", "_ZTI")) for name in undefined)


@pytest.mark.parametrize(("define", "diagnostic"), list(GUARDS.items()))
def test_guards_reject_offending_code(define: str, diagnostic: str, tmp_path: Path) -> None:
    result, _ = compile_cxx(f"-D{define}", "-fsyntax-only", POISON_TU)
    assert result.returncode != 0
    assert diagnostic in result.stderr


@pytest.mark.parametrize("level", LEVELS_TESTED)
def test_every_algorithm_builds_with_werror_at_other_levels(level: str, tmp_path: Path) -> None:
    """-O2 is what the tests run; a firmware or host build may use another level, whose
    warnings differ (GCC 12 -O3 once saw the LP's phase-1 loop run past its arrays)."""
    result, _ = compile_cxx(level, "-c", levels_source(tmp_path), output="levels.o")
    assert result.returncode == 0, result.stderr
