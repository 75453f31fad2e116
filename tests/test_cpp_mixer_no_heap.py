"""The mixer runs without heap (cpp/tests/test_mixer_no_heap.cpp replaces every global
operator new by std::abort, and is linked so that malloc, calloc, realloc and free called
from it abort too) on every fast path (4, 8, 12, 16 rotors with 4 axes; 6 axes), and gives
the pybind11 module's results, number for number, for the same tables and command
sequences (NaN, inf and 1e30 included): the binding runs the same Mixer<N, 4> (and
Mixer<6, 6>) for every rotor count up to the header's 16."""

from __future__ import annotations

import shutil
import signal
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

import shared_builds
from mixer_py import _core

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "cpp" / "tests" / "test_mixer_no_heap.cpp"
FLAGS = ["-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-Wdouble-promotion"]
FLAGS += ["-fno-exceptions", "-fno-rtti", "-O2"]
C_HEAP = ("malloc", "calloc", "realloc", "free")
WRAP = "-Wl," + ",".join(f"--wrap={name}" for name in C_HEAP)
TABLES = {"quad_x": 4, "ring8": 8, "ring12": 12, "ring16": 16, "hex6": 6}
AXES = ("roll", "pitch", "yaw", "fx", "fy", "thrust")
Floats = NDArray[np.float32]


COMMAND = [shutil.which("g++") or "g++", *FLAGS, "-I", str(ROOT / "cpp" / "include"),
           "-I", "/usr/include/eigen3", str(SOURCE), WRAP]  # fmt: skip


def prebuild(names: set[str]) -> None:
    """Start the build the selected tests will ask for (tests/conftest.py)."""
    if names - {"test_the_binding_limit_is_the_headers"}:
        shared_builds.start(COMMAND, "test_mixer_no_heap")


@pytest.fixture(scope="module")
def program() -> Path:
    result, exe = shared_builds.build(COMMAND, "test_mixer_no_heap")
    assert result.returncode == 0, result.stderr
    return exe


@dataclass
class Table:
    n: int
    m: int
    rows: dict[str, list[str]] = field(default_factory=dict)  # axes, mix, ... as printed

    def floats(self, name: str) -> Floats:
        return np.array([float(w) for w in self.rows[name]], dtype=np.float32)


@dataclass
class Case:
    header: list[str]  # table algorithm airmode f idle slew headroom dt stopped rows budget reserve
    rows: list[list[float]] = field(default_factory=list)


def parse(text: str) -> tuple[dict[str, Table], list[Case]]:
    tables: dict[str, Table] = {}
    cases: list[Case] = []
    current = Table(0, 0)
    for line in text.splitlines():
        tag, *words = line.split()
        if tag == "table":
            current = tables[words[0]] = Table(int(words[1]), int(words[2]))
        elif tag == "case":
            cases.append(Case(words))
        elif tag == "row":
            cases[-1].rows.append([float(w) for w in words])
        elif tag in ("corrupt", "ensure_calls"):
            continue
        else:
            current.rows[tag] = words
    return tables, cases


def make_mixer(table: Table, header: list[str]) -> _core.Mixer:
    n, m = table.n, table.m
    mixer = _core.Mixer(
        [AXES[int(a)] for a in table.rows["axes"]],
        table.floats("mix").reshape(n, m),
        table.floats("effectiveness").reshape(m, n),
        table.floats("output_min"),
        table.floats("output_max"),
    )
    algorithm, airmode, f, idle, slew, headroom = header[1:7]
    mixer.algorithm = ("clip", "px4", "px4-ca", "prioritized")[int(algorithm)]
    mixer.airmode = int(airmode)
    mixer.thrust_model_factor = float(f)
    mixer.idle = float(idle)
    mixer.slew_rate = float(slew)
    mixer.yaw_headroom = float(headroom)
    mixer.set_stopped(int(header[8]))
    mixer.budget, mixer.yaw_reserve = float(header[10]), float(header[11])
    return mixer


@pytest.mark.parametrize("probe", ["new", *C_HEAP])
def test_every_heap_entry_aborts(program: Path, probe: str) -> None:
    result = subprocess.run([str(program), f"--probe-{probe}"], capture_output=True, check=False)
    assert result.returncode == -signal.SIGABRT


def test_the_binding_limit_is_the_headers() -> None:
    store = (ROOT / "cpp" / "src" / "bindings" / "mixer_store.hpp").read_text()
    assert "constexpr int kRotors = mixer::kMaxRotors;" in store
    header = (ROOT / "cpp" / "include" / "mixer" / "tables.hpp").read_text()
    assert f"inline constexpr int kMaxRotors = {max(TABLES.values())};" in header


def test_no_heap_program_matches_the_binding(program: Path) -> None:
    result = subprocess.run([str(program)], capture_output=True, text=True, check=True)
    tables, cases = parse(result.stdout)
    assert {name: table.n for name, table in tables.items()} == TABLES
    assert len(cases) == 12 * len(TABLES)
    specials = 0
    for case in cases:
        table = tables[case.header[0]]
        n, m = table.n, table.m
        assert len(case.rows) == int(case.header[9])
        data = np.array(case.rows)
        commands = data[:, :m].astype(np.float32)
        specials += int(np.sum(~np.isfinite(commands) | (np.abs(commands) > 1e29)))
        got = make_mixer(table, case.header).mix_batch(commands, float(case.header[7]))
        if case.header[1] != "3":  # %.9g round-trips a float32: bit for bit (prioritized: below)
            expected_outputs = data[:, m : m + n].astype(np.float32)
            np.testing.assert_array_equal(got.outputs, expected_outputs, err_msg=str(case.header))
        start = m
        for name, width in (("outputs", n), ("thrust", n), ("achieved", m), ("unallocated", m)):
            expected = data[:, start : start + width]
            np.testing.assert_allclose(getattr(got, name), expected, rtol=0, atol=1e-6)
            start += width
        for name, width in (("saturation", m), ("motor_limit", n)):
            np.testing.assert_array_equal(getattr(got, name), data[:, start : start + width])
            start += width
        np.testing.assert_array_equal(got.flags, data[:, start])
        assert np.all(np.isfinite(got.outputs))
    assert specials > 500  # the sequences really contain NaN, inf and 1e30


def test_corrupt_tables_and_config_fall_back_safely(program: Path) -> None:
    """Without a raising handler (firmware), MIXER_ENSURE failures clamp and flag."""
    result = subprocess.run([str(program)], capture_output=True, text=True, check=True)
    lines = [line.split() for line in result.stdout.splitlines()]
    rows = np.array([[float(w) for w in line[1:]] for line in lines if line[0] == "corrupt"])
    calls = [int(line[1]) for line in lines if line[0] == "ensure_calls"]
    assert rows.shape == (200, 5)
    outputs, flags = rows[:, :4], rows[:, 4].astype(np.int64)
    assert np.all(np.isfinite(outputs)) and np.all((outputs >= 0.0) & (outputs <= 1.0))
    assert np.all(flags & _core.FLAG_ENSURE_FAILED)  # tables and config were clamped
    assert calls == [3 + 3 + 100]  # 3 table checks, 3 config fields, dt < 0 on every 2nd row
