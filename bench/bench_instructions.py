"""Instructions per mix, counted with valgrind (callgrind): free of the shared machine's
load, unlike the timings of bench_mixer.py. The same 1,024 varied commands as that bench,
the repository's airframes (tables from `mixer-py generate`), px4 airmode 1 and prioritized,
and their ratio (issue 9's target: prioritized <= px4 on flat frames). Each count is
(4 passes - 1 pass) / 3,072 mixes: start-up and table set-up cancel.

    python3 bench/bench_instructions.py
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))
from bench_mixer import AIRFRAMES, CXXFLAGS, airframe_headers  # noqa: E402

SOURCE = ROOT / "bench" / "bench_instructions.cpp"
ALGORITHMS = (("px4", 1), ("prioritized", 3))


def instructions(exe: Path, reps: int, airframe: str, algorithm: int) -> int:
    done = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                           str(exe), str(reps), airframe, str(algorithm)],
                          capture_output=True, text=True, check=True)  # fmt: skip
    found = re.search(r"Collected : (\d+)", done.stderr)
    assert found, done.stderr
    return int(found.group(1))


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "bench_instructions"
        include = ["-I", str(ROOT / "cpp" / "include"), "-I", "/usr/include/eigen3"]
        include += airframe_headers(Path(tmp))
        subprocess.run(["g++", *CXXFLAGS, *include, str(SOURCE), "-o", str(exe)], check=True)
        print("instructions per mix (valgrind, x86-64, g++ -O2), px4 airmode 1 and prioritized:")
        print(f"{'airframe':16} {'px4':>8} {'prioritized':>12} {'ratio':>7}")
        for name in AIRFRAMES:
            if not (ROOT / "airframes" / f"{name}.toml").exists():
                continue
            per = {}
            for label, algorithm in ALGORITHMS:
                four, one = (instructions(exe, r, name, algorithm) for r in (4, 1))
                per[label] = (four - one) / (3 * 1024)
            print(f"{name:16} {per['px4']:8.0f} {per['prioritized']:12.0f}"
                  f" {per['prioritized'] / per['px4']:7.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
