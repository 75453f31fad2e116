"""Writes docs/firmware.md: the mixer on a Cortex-M4F (arm-none-eabi-g++ -O2, the toolchain
file in firmware/), per airframe and algorithm, measured under qemu-system-arm.

- images: one per algorithm (Mixer<N, M, Algorithm::X>: that algorithm alone linked) and
  one linking all four (Mixer<N, M>, chosen by config); every Mixer, the prioritized one
  included, is a constexpr object (in .rodata, one per case: the px4 image holds three),
  so no image links the set-up (tests/test_firmware.py checks nm);
- size: .text is the sum of the library's functions (namespace mixer, nm -S, once per
  address: a constructor's C1 and C2 names share one body); .rodata, .data, .bss are the
  test firmware's sections less those of the same firmware with no mixer call
  (MIXER_NO_MIX): the tables and the constexpr Mixers, no start-up code;
- stack of one mix call (firmware/src/mix_vectors.cpp's mix_call, out of line, and all it
  calls): the bound is the deepest call chain in the linked image (tools/stack_usage.py,
  from the disassembly: every path, the rare ones the vectors never take included); the
  measured figure is the deepest the vectors reached, by painting the stack under QEMU;
- instructions per mix: mean and worst over the 400 test vectors (half with a stopped
  rotor), counted with qemu -icount shift=0 (one instruction per virtual ns) and SysTick;
- microseconds at 168 MHz, taking one instruction per cycle (an estimate: the Cortex-M4
  needs 14 cycles for a float division and more for a flash wait state).

Usage: python3 tools/firmware_report.py [--output docs/firmware.md]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))
from test_firmware import AIRFRAME_NAMES, QEMU, build_target, stack_bound  # noqa: E402

CLOCK_MHZ = 168.0


def mixer_text(elf: Path) -> int:
    """Bytes of the library's own functions (namespace mixer, nm sizes): what the image
    links for the mixer, the harness that calls it not counted. A function is counted once
    per address: the names GCC gives one body (a constructor's C1 and C2 aliases) are not
    two functions."""
    out = subprocess.run(["arm-none-eabi-nm", "-S", str(elf)], capture_output=True, text=True,
                         check=True).stdout  # fmt: skip
    sizes: dict[int, int] = {}
    for line in out.splitlines():
        fields = line.split()
        if (
            len(fields) == 4
            and fields[2] in "tTwW"
            and fields[3].startswith(("_ZN5mixer", "_ZNK5mixer"))
        ):
            address = int(fields[0], 16)
            sizes[address] = max(sizes.get(address, 0), int(fields[1], 16))
    return sum(sizes.values())


def sections(elf: Path) -> dict[str, int]:
    out = subprocess.run(["arm-none-eabi-size", "-A", str(elf)], capture_output=True, text=True,
                         check=True).stdout  # fmt: skip
    found = dict(re.findall(r"^\.(\w+)\s+(\d+)", out, flags=re.MULTILINE))
    return {name: int(found.get(name, 0)) for name in ("text", "rodata", "data", "bss")}


def measured(elf: Path, what: str) -> dict[str, tuple[int, int]]:
    """Per case, the two numbers of the firmware's "<case> <what> <a> <b>" lines under QEMU:
    instructions (mean, worst) or stack (bytes, the vector that reached it)."""
    done = subprocess.run([*QEMU, str(elf)], capture_output=True, text=True, check=True,
                          timeout=120)  # fmt: skip
    out = done.stdout + done.stderr  # semihosting writes to QEMU's stderr
    return {name: (int(a), int(b)) for name, a, b in
            re.findall(rf"^(\w+) {what} (\d+) (\d+)$", out, flags=re.MULTILINE)}  # fmt: skip


# (image, what it links): MIXER_ALGORITHM of the build ("" = all algorithms).
IMAGES = (("Clip", "clip"), ("Px4", "px4"), ("Px4Ca", "px4-ca"), ("Prioritized", "prioritized"),
          ("", "all"))  # fmt: skip


def report() -> str:
    lines = [
        "# The mixer as firmware (Cortex-M4F)",
        "",
        "Written by `python3 tools/firmware_report.py` (method in its docstring): Debian's",
        "arm-none-eabi-g++ 12, `-O2 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16",
        "-fno-exceptions -fno-rtti`, newlib-nano, `--gc-sections`; run in qemu-system-arm",
        "(mps2-an386). One image per algorithm (`Mixer<N, M, Algorithm::X>` links that one",
        "alone) and one linking all (`Mixer<N, M>`, chosen by config, its rows under `all`);",
        ".text: the library's functions (nm); the other sections: the image less one without",
        "a mix call (tables and Mixer objects). The Mixers, the prioritized one included, are",
        "`constexpr` objects in .rodata (one per row of the image: the px4 image holds three):",
        "the compiler runs their set-up, and no image links it.",
        "`tests/test_firmware.py` checks that the outputs are bit-identical to the host's.",
        "",
        "Stack: of one mix call, the bound over every path (the deepest call chain of the",
        "image's disassembly, `tools/stack_usage.py`) / the deepest the vectors reached",
        "(the stack painted, under QEMU). Target: 256 B.",
        "",
        "| airframe | links | case | .text | .rodata | .data | .bss | stack (B), bound / measured"
        " | instructions per"
        " mix, mean / worst | us at 168 MHz, mean / worst |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        for name in AIRFRAME_NAMES:
            base = sections(build_target(Path(tmp), name, "-O2;-DMIXER_NO_MIX"))
            for algorithm, links in IMAGES:
                elf = build_target(Path(tmp), name, "-O2", algorithm)
                size = sections(elf)
                own = {k: size[k] - base[k] for k in size}
                own["text"] = mixer_text(elf)
                bound = stack_bound(elf)
                stack = measured(elf, "stack")
                for case, (mean, worst) in measured(elf, "instructions").items():
                    lines.append(
                        f"| {name} | {links} | {case} | {own['text']} | {own['rodata']} |"
                        f" {own['data']} | {own['bss']} | {bound} / {stack[case][0]} |"
                        f" {mean} / {worst} |"
                        f" {mean / CLOCK_MHZ:.1f} / {worst / CLOCK_MHZ:.1f} |"
                    )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", default=str(REPO / "docs" / "firmware.md"))
    args = parser.parse_args()
    text = report()
    Path(args.output).write_text(text)
    print(text)


if __name__ == "__main__":
    main()
