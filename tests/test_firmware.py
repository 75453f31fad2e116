"""The mixer as firmware: built for a Cortex-M4F with the CMake toolchain file in firmware/,
run under qemu-system-arm (mps2-an386, semihosting), bit-identical to the host build of the
same vectors (the headers pin floating-point contraction themselves), and linking no heap,
exception, RTTI, errno, I/O or double-precision code at -O2 and -Os, with and without NDEBUG.

tools/bootstrap.sh installs the toolchain (gcc-arm-none-eabi, newlib, qemu-system-arm)."""

from __future__ import annotations

import importlib.util
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import AIRFRAMES, REPO
from mixer_py import load_airframe, mixer_tables
from mixer_py.tables import cpp_header

_SPEC = importlib.util.spec_from_file_location("stack_usage", REPO / "tools" / "stack_usage.py")
assert _SPEC is not None and _SPEC.loader is not None
stack_usage = importlib.util.module_from_spec(_SPEC)
sys.modules["stack_usage"] = stack_usage  # (its dataclasses look their module up)
_SPEC.loader.exec_module(stack_usage)

FIRMWARE = REPO / "firmware"
TOOLCHAIN = FIRMWARE / "toolchain" / "cortex-m4f.cmake"
AIRFRAME_NAMES = ("quad_x", "fx6", "octa_x", "nfx6")
QEMU = ["qemu-system-arm", "-machine", "mps2-an386", "-cpu", "cortex-m4", "-nographic",
        "-semihosting", "-icount", "shift=0", "-kernel"]  # fmt: skip
# Symbols no firmware image of the mixer may contain (nm of the linked image).
FORBIDDEN = re.compile(
    r"^(malloc|calloc|realloc|free|_sbrk|_malloc_r|__errno|_impure_ptr|impure_data|"
    r"__assert_func|abort|printf|fprintf|puts|sqrtf|sqrt|__cxa_\w+|__gxx_personality_v0|"
    r"_ZTI\w+|__aeabi_d\w+|__aeabi_f2d|__aeabi_d2f|_Unwind_\w+)$"
)
# The Mixer's set-up (nm -C names): constexpr, run by the compiler for the images' constexpr
# Mixers (firmware/src/mix_vectors.cpp), so no image links it, the prioritized one's neither.
SET_UP = re.compile(
    r"mixer::(make_prioritized_tables|make_zonotope_facets|make_null_space|make_crash_basis|"
    r"set_zonotope_limits|set_prioritized_limits|zonotope_bounds|check_tables|prepare_tables|"
    r"prepare_config|validate_config|detail::(normal_to|add_normal|orthogonalize))\b|"
    r"mixer::Mixer<[^>]*>::(Mixer|set_config)\("
)


def set_up_symbols(elf: Path) -> list[str]:
    nm = subprocess.run(["arm-none-eabi-nm", "-C", str(elf)], capture_output=True, text=True,
                        check=True).stdout  # fmt: skip
    return [line for line in nm.splitlines() if SET_UP.search(line)]


def generated(tmp: Path, name: str) -> Path:
    tables = mixer_tables(load_airframe(AIRFRAMES / f"{name}.toml"))
    header = tmp / f"{name}.hpp"
    header.write_text(cpp_header(tables, "0" * 64, "test"))
    return header


def build_target(tmp: Path, name: str, optimize: str = "-O2", algorithm: str = "") -> Path:
    """The test firmware for airframe `name`; algorithm (Clip, Px4, Px4Ca, Prioritized):
    an image linking that one alone (else all, chosen by config)."""
    header = generated(tmp, name)
    build = tmp / f"build_{name}_{optimize.replace(';', '_').replace('-', '')}{algorithm}"
    cmake = shutil.which("cmake") or "cmake"
    configure = [cmake, "-S", str(FIRMWARE), "-B", str(build), "-G", "Ninja",
                 f"-DCMAKE_TOOLCHAIN_FILE={TOOLCHAIN}", f"-DMIXER_TABLES_HEADER={header}",
                 f"-DMIXER_TABLES=mixer_tables::{name}::tables",
                 f"-DMIXER_OPTIMIZE={optimize}", f"-DMIXER_ALGORITHM={algorithm}"]  # fmt: skip
    for command in (configure, [cmake, "--build", str(build)]):
        done = subprocess.run(command, capture_output=True, text=True, check=False, timeout=300)
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return build / "mix_vectors.elf"


def run_target(elf: Path) -> dict[str, str]:
    done = subprocess.run([*QEMU, str(elf)], capture_output=True, text=True, check=False,
                          timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    out = done.stdout + done.stderr  # semihosting writes to QEMU's stderr
    check_stack(elf, out)
    return hashes(out)


def stack_bound(elf: Path) -> int:
    """Bytes: the deepest chain below the firmware's mix_call (tools/stack_usage.py)."""
    return int(stack_usage.worst_chain(elf, "::mix_call(").depth)


def check_stack(elf: Path, out: str) -> None:
    # Every case's measured stack (the firmware paints it: mix_vectors.cpp, stack_of_mix) is
    # within the static bound of the image's disassembly, and both within the painted 16 KB:
    # a frame the analysis missed, or a paint that no longer sees the calls, fails here.
    cases = re.findall(r"^(\w+) [0-9a-f]{16}$", out, flags=re.MULTILINE)
    used = dict(re.findall(r"^(\w+) stack (\d+) \d+$", out, flags=re.MULTILINE))
    bound = stack_bound(elf)
    assert cases and sorted(used) == sorted(cases), out
    assert all(0 < int(b) <= bound < 16384 for b in used.values()), (used, bound)


def run_host(tmp: Path, name: str, extra: tuple[str, ...] = ()) -> dict[str, str]:
    """The same vectors built for the host (extra: more g++ flags)."""
    header = generated(tmp, name)
    exe = tmp / f"host_{name}{len(extra)}"
    command = ["g++", "-std=gnu++17", "-O2", *extra, "-Wall", "-Wextra", "-Wpedantic", "-Werror",
               "-fno-exceptions", "-fno-rtti", "-I", str(REPO / "cpp" / "include"), "-I",
               str(REPO / "cpp" / "tests"), "-isystem",
               "/usr/include/eigen3", "-include", str(header),
               f"-DMIXER_TABLES=mixer_tables::{name}::tables",
               str(FIRMWARE / "src" / "mix_vectors.cpp"), "-o", str(exe)]  # fmt: skip
    done = subprocess.run(command, capture_output=True, text=True, check=False, timeout=300)
    assert done.returncode == 0, done.stderr
    return hashes(subprocess.run([exe], capture_output=True, text=True, check=True).stdout)


def hashes(output: str) -> dict[str, str]:
    found = dict(re.findall(r"^(\w+) ([0-9a-f]{16})$", output, flags=re.MULTILINE))
    assert len(found) >= 5, output
    return found


@pytest.mark.parametrize("name", AIRFRAME_NAMES)
def test_the_target_mixes_bit_for_bit_like_the_host(name, tmp_path):
    elf = build_target(tmp_path, name)
    target = run_target(elf)
    assert target == run_host(tmp_path, name)
    assert set_up_symbols(elf) == []  # every case's Mixer built at compile time


@pytest.mark.parametrize("name", ["hex_x", "coax_x8", "reversible_quad"])
def test_the_scalar_px4_path_mixes_like_the_sse2_path_on_the_host(name, tmp_path):
    # Without __SSE2__ (a Cortex-M's paths, as tests/test_cpp_fast_paths.py builds them) px4
    # runs px4_scalar.hpp: its bit windows skip motors inside their limits, which must give
    # the SSE2 path's floats on frames the target test does not build: unusable entries
    # (coax_x8's coaxial pairs), output_min < 0 (reversible_quad), six rotors.
    scalar = run_host(tmp_path, name, ("-U__SSE2__", "-DEIGEN_DONT_VECTORIZE"))
    assert scalar == run_host(tmp_path, name)


@pytest.mark.parametrize("optimize", ["-O2", "-Os", "-O2;-DNDEBUG", "-Os;-DNDEBUG"])
def test_the_image_links_nothing_a_flight_controller_forbids(optimize, tmp_path):
    elf = build_target(tmp_path, "octa_x", optimize)
    nm = subprocess.run(["arm-none-eabi-nm", str(elf)], capture_output=True, text=True,
                        check=True)  # fmt: skip
    symbols = {line.split()[-1] for line in nm.stdout.splitlines() if line.strip()}
    assert sorted(s for s in symbols if FORBIDDEN.match(s)) == []
    assert any("5Mixer" in s for s in symbols)  # the mixer is in it (not optimized away)


def test_a_one_algorithm_image_links_it_alone_with_its_mixers_in_flash(tmp_path):
    # Mixer<N, M, Algorithm::X> (linked.hpp): the image holds X's code and nothing else, its
    # constexpr Mixers (firmware/src/mix_vectors.cpp, CaseMixer) are read-only data, and its
    # outputs are still the host's (the host build links all algorithms).
    host = run_host(tmp_path, "octa_x")
    symbols_of = {}
    for algorithm in ("Clip", "Px4"):
        elf = build_target(tmp_path, "octa_x", "-O2", algorithm)
        done = subprocess.run([*QEMU, str(elf)], capture_output=True, text=True, check=True,
                              timeout=120)  # fmt: skip
        check_stack(elf, done.stdout + done.stderr)
        found = dict(re.findall(r"^(\w+) ([0-9a-f]{16})$", done.stdout + done.stderr,
                                flags=re.MULTILINE))  # fmt: skip
        expected = ["clip"] if algorithm == "Clip" else ["px4_airmode0", "px4_airmode1",
                                                         "px4_airmode2"]  # fmt: skip
        assert found == {case: host[case] for case in expected}
        nm = subprocess.run(["arm-none-eabi-nm", "-C", str(elf)], capture_output=True,
                            text=True, check=True).stdout  # fmt: skip
        mixers = [line.split()[1] for line in nm.splitlines() if "::kMixer" in line]
        assert mixers and set(mixers) == {"r"}  # .rodata: no copy in RAM, no constructor
        symbols_of[algorithm] = nm
        size = subprocess.run(["arm-none-eabi-size", "-A", str(elf)], capture_output=True,
                              text=True, check=True).stdout  # fmt: skip
        assert re.search(r"^\.data\s+0\s", size, flags=re.MULTILINE)
    # px4's functions take its prepared columns (Px4Column): in the px4 image only
    assert "Px4Column" not in symbols_of["Clip"] and "Px4Column" in symbols_of["Px4"]
    assert "desaturate" not in symbols_of["Clip"]
    assert all("prioritized_mix" not in nm for nm in symbols_of.values())


@pytest.mark.parametrize("name", ["octa_x", "nfx6"])
def test_the_prioritized_image_holds_its_mixer_in_flash_and_no_set_up(name, tmp_path):
    # Mixer<N, M, Algorithm::Prioritized> built at compile time: its tables (null space,
    # crash basis and, for octa_x, the closed form's slabs; nfx6 has none) are .rodata, the
    # image links none of the functions that build them (SET_UP), and it mixes as the
    # host's run-time build does (which links every algorithm).
    elf = build_target(tmp_path, name, "-O2", "Prioritized")
    done = subprocess.run([*QEMU, str(elf)], capture_output=True, text=True, check=True,
                          timeout=120)  # fmt: skip
    check_stack(elf, done.stdout + done.stderr)
    found = dict(re.findall(r"^(\w+) ([0-9a-f]{16})$", done.stdout + done.stderr,
                            flags=re.MULTILINE))  # fmt: skip
    assert found == {"prioritized": run_host(tmp_path, name)["prioritized"]}
    assert set_up_symbols(elf) == []
    nm = subprocess.run(["arm-none-eabi-nm", "-C", str(elf)], capture_output=True, text=True,
                        check=True).stdout  # fmt: skip
    mixers = [line.split()[1] for line in nm.splitlines() if "::kMixer" in line]
    assert mixers == ["r"]  # one Mixer, read-only data: no copy in RAM, no constructor
    assert "prioritized_mix" in nm  # (the mixer is in it)
    size = subprocess.run(["arm-none-eabi-size", "-A", str(elf)], capture_output=True,
                          text=True, check=True).stdout  # fmt: skip
    assert re.search(r"^\.data\s+0\s", size, flags=re.MULTILINE)


def test_the_clip_image_runs_the_m4_clip_cycle(tmp_path):
    # Planted fault: MIXER_PORTABLE_ONLY compiles the Cortex-M4F clip cycle out
    # (clip_cycle_m4.hpp), so the same image takes the portable one. Both must give the host's
    # hash, and the portable one must execute more instructions (QEMU icount: exact): were the
    # Thumb-2 cycle not what runs, the two counts would be the same.
    host = run_host(tmp_path, "octa_x")
    counts = {}
    for optimize in ("-O2", "-O2;-DMIXER_PORTABLE_ONLY"):
        elf = build_target(tmp_path, "octa_x", optimize, "Clip")
        done = subprocess.run([*QEMU, str(elf)], capture_output=True, text=True, check=True,
                              timeout=120)  # fmt: skip
        out = done.stdout + done.stderr
        found = dict(re.findall(r"^(\w+) ([0-9a-f]{16})$", out, flags=re.MULTILINE))
        assert found == {"clip": host["clip"]}
        mean = re.search(r"^clip instructions (\d+) \d+$", out, flags=re.MULTILINE)
        assert mean is not None, out
        counts[optimize] = int(mean.group(1))
    assert counts["-O2"] < counts["-O2;-DMIXER_PORTABLE_ONLY"], counts


CHAIN_PROGRAM = """
volatile int sink;
__attribute__((noinline)) void leaf(int n) { volatile char big[200]; big[n] = 1; sink = big[3]; }
__attribute__((noinline)) void middle(int n) { volatile int a[10]; a[n] = n; leaf(a[2]); }
__attribute__((noinline)) void other(int n) { volatile int a[4]; a[n] = n; sink = a[1]; }
extern "C" void start_a(int n) { if (n) middle(n); else other(n); sink = 0; }
__attribute__((noinline)) int again(int n);
__attribute__((noinline)) int back(int n) { volatile int a[2]; a[0] = n; return again(a[0]); }
__attribute__((noinline)) int again(int n) { return n > 0 ? back(n - 1) + 1 : 0; }
extern "C" int start_b(int n) { return again(n); }
"""


def test_the_stack_bound_is_the_deepest_chain_of_frames(tmp_path):
    # tools/stack_usage.py on a program whose frames GCC itself reports (-fstack-usage):
    # each function's frame read from the disassembly is GCC's; start_a's bound is its frame
    # and leaf's, middle's not stacked (middle calls leaf as a tail call, after popping its
    # frame: at -O2 GCC does), nor other's (the shallower branch); a recursion has no bound.
    source = tmp_path / "chain.cpp"
    source.write_text(CHAIN_PROGRAM)
    elf = tmp_path / "chain.elf"
    subprocess.run(["arm-none-eabi-g++", "-mcpu=cortex-m4", "-mthumb", "-O2", "-fstack-usage",
                    "-nostdlib", "-Wl,-e,start_a", str(source), "-o", str(elf)], check=True,
                   cwd=tmp_path)  # fmt: skip
    su = "".join(p.read_text() for p in tmp_path.glob("*.su"))  # (GCC names it after -o)
    frames = {m.group(1): int(m.group(2)) for m in re.finditer(r" (\w+)\([^\t]*\)\t(\d+)", su)}
    table = stack_usage.functions(elf)
    assert {name.split("(")[0]: f.frame for name, f in table.items()} == frames
    assert "leaf(int)" in table["middle(int)"].tail_calls
    chain = stack_usage.worst_chain(elf, "start_a")
    assert [name for name, _ in chain.path] == ["start_a", "leaf(int)"]
    assert chain.depth == frames["start_a"] + frames["leaf"] == 208
    assert not chain.indirect
    with pytest.raises(ValueError, match="recursion"):
        stack_usage.worst_chain(elf, "start_b")
