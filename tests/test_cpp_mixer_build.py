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


def compile_cxx(*args: str | Path) -> subprocess.CompletedProcess[str]:
    command = [CXX, *STRICT, "-I", str(INCLUDE), "-I", str(EIGEN), *map(str, args)]
    return subprocess.run(command, capture_output=True, text=True, check=False)


@pytest.mark.parametrize("header", HEADERS)
def test_header_compiles_standalone(header: str, tmp_path: Path) -> None:
    source = tmp_path / "only.cpp"
    source.write_text(f'#include "mixer/{header}"\n#include "mixer/{header}"\n')
    result = compile_cxx("-fsyntax-only", source)
    assert result.returncode == 0, result.stderr


def test_umbrella_includes_every_header() -> None:
    umbrella = (INCLUDE / "mixer" / "mixer.hpp").read_text()
    missing = [h for h in HEADERS if h != "mixer.hpp" and f'"mixer/{h}"' not in umbrella]
    assert missing == []


def test_float_only_unit_builds_and_links_nothing_forbidden(tmp_path: Path) -> None:
    obj = tmp_path / "poison.o"
    result = compile_cxx("-Wconversion", "-Wshadow", "-O2", "-c", POISON_TU, "-o", obj)
    assert result.returncode == 0, result.stderr
    nm = subprocess.run(["nm", "-u", str(obj)], capture_output=True, text=True, check=True)
    undefined = {line.split()[-1] for line in nm.stdout.splitlines() if line.strip()}
    assert undefined & FORBIDDEN == set()
    assert not any(name.startswith(("_Znw", "_Zna", "_ZTI")) for name in undefined)


@pytest.mark.parametrize(
    ("define", "diagnostic"),
    [("MIXER_SELFTEST_POISON", "poisoned"), ("MIXER_SELFTEST_PROMOTION", "double-promotion")],
)
def test_guards_reject_offending_code(define: str, diagnostic: str, tmp_path: Path) -> None:
    result = compile_cxx(f"-D{define}", "-fsyntax-only", POISON_TU)
    assert result.returncode != 0
    assert diagnostic in result.stderr


@pytest.mark.parametrize("level", ["-O1", "-O3", "-Os"])
def test_every_algorithm_builds_with_werror_at_other_levels(level: str, tmp_path: Path) -> None:
    """-O2 is what the tests run; a firmware or host build may use another level, whose
    warnings differ (GCC 12 -O3 once saw the LP's phase-1 loop run past its arrays)."""
    source = tmp_path / "levels.cpp"
    source.write_text(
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
    result = compile_cxx(level, "-c", source, "-o", tmp_path / "levels.o")
    assert result.returncode == 0, result.stderr
