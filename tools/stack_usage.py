"""The deepest stack a call can reach in a linked Cortex-M image, read from its disassembly:
a static bound on what tools/firmware_report.py also measures by painting the stack.

Each function's frame is the sum of the instructions that lower the stack pointer in it
(push, stmdb sp!, vpush, sub sp, str ..., [sp, #-n]!): GCC sets a frame up once per call,
so the sum bounds it, the spill area of arguments passed on the stack included (which
-fstack-usage leaves out). A call (bl) adds the callee's depth to the caller's frame; an
unconditional branch to another function is a tail call, made with the caller's frame
popped; a conditional one is counted as a call (a bound), except to the address right after
the function (a label GCC leaves there for a switch default it knows unreachable, which
objdump names after the next function). An indirect call (blx rN, bx to a register other
than lr) is reported, not followed: in the mixer it is the precondition handler
(mixer/ensure.hpp), which firmware leaves unset. Recursion has no static bound: an error.

    python3 tools/stack_usage.py ELF FUNCTION   (FUNCTION: a substring of its demangled name)
"""

from __future__ import annotations

import itertools
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

_HEADER = re.compile(r"^([0-9a-f]+) <(.+)>:$")
_LINE = re.compile(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$")
_TARGET = re.compile(r"^([0-9a-f]+) <")
_BRANCH = re.compile(r"b(eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?")
_REGISTERS = re.compile(r"\{([^}]*)\}")


@dataclass
class Function:
    frame: int = 0
    calls: set[str] = field(default_factory=set)
    tail_calls: set[str] = field(default_factory=set)
    indirect: bool = False


@dataclass(frozen=True)
class Chain:
    depth: int  # bytes
    path: tuple[tuple[str, int], ...]  # (function, its frame) from the entry down
    indirect: bool  # an indirect call on some path (not followed)


def _register_bytes(operands: str, vector: bool) -> int:
    found = _REGISTERS.search(operands)
    if found is None:
        return 0
    total = 0
    for item in found.group(1).split(","):
        item = item.strip()
        first, _, last = item.partition("-")
        count = int(last[1:]) - int(first[1:]) + 1 if last else 1
        total += count * (8 if vector and first.startswith("d") else 4)
    return total


def _lowers_sp(mnemonic: str, operands: str) -> int:
    """Bytes by which one instruction lowers the stack pointer (0 if it does not)."""
    base = mnemonic.split(".")[0]
    if base == "push" or (base == "stmdb" and operands.startswith("sp!")):
        return _register_bytes(operands, vector=False)
    if base == "vpush" or (base == "vstmdb" and operands.startswith("sp!")):
        return _register_bytes(operands, vector=True)
    if base in ("sub", "subw") and re.match(r"sp, (sp, )?#", operands):
        return int(operands.rsplit("#", 1)[1].split()[0], 0)
    pre_indexed = re.search(r"\[sp, #-(\d+)\]!", operands)
    if base.startswith(("str", "vstr")) and pre_indexed:
        return int(pre_indexed.group(1))
    return 0


def functions(elf: Path) -> dict[str, Function]:
    out = subprocess.run(["arm-none-eabi-objdump", "-d", "-C", "--no-show-raw-insn", str(elf)],
                         capture_output=True, text=True, check=True).stdout  # fmt: skip
    found: dict[str, Function] = {}
    starts: dict[int, str] = {}  # a function's first address -> its name
    branches: list[tuple[str, str, int]] = []  # (function, mnemonic, target address)
    current: Function | None = None
    name = ""
    for line in out.splitlines():
        header = _HEADER.match(line)
        if header:
            name = header.group(2)
            starts[int(header.group(1), 16)] = name
            current = found.setdefault(name, Function())
            continue
        instruction = _LINE.match(line)
        if current is None or instruction is None:
            continue
        mnemonic, operands = instruction.group(2), instruction.group(3)
        current.frame += _lowers_sp(mnemonic, operands)
        base = mnemonic.split(".")[0]
        target = _TARGET.match(operands)
        if base == "blx" or (base == "bx" and not operands.startswith("lr")):
            current.indirect = True
        elif target and (base == "bl" or _BRANCH.fullmatch(base)):
            branches.append((name, base, int(target.group(1), 16)))
    order = sorted(starts)
    following = {starts[a]: starts[b] for a, b in itertools.pairwise(order)}
    for caller, base, address in branches:
        callee = starts.get(address)  # None: a branch inside a function
        if callee is None or callee == caller:
            continue
        if base == "b":
            found[caller].tail_calls.add(callee)  # a sibling call: the frame popped before
        elif base == "bl" or following.get(caller) != callee:
            found[caller].calls.add(callee)  # a conditional one counted as a call: a bound
        # else: a conditional branch to this function's end (the next one's first address),
        # a label GCC leaves there for a switch default it knows unreachable
    return found


def worst_chain(elf: Path, entry: str) -> Chain:
    """The deepest chain from the function whose demangled name contains `entry`."""
    table = functions(elf)
    starts = [name for name in table if entry in name]
    if len(starts) != 1:
        raise ValueError(f"{elf}: {len(starts)} functions match {entry!r}")

    known: dict[str, Chain] = {}
    visiting: set[str] = set()

    def depth(name: str) -> Chain:
        if name in known:
            return known[name]
        if name in visiting:
            raise ValueError(f"{elf}: recursion through {name}: no static bound")
        visiting.add(name)
        f = table.get(name, Function())
        below = [depth(c) for c in sorted(f.calls)]
        deepest = max(below, key=lambda c: c.depth, default=Chain(0, (), False))
        here = Chain(f.frame + deepest.depth, ((name, f.frame), *deepest.path),
                     f.indirect or any(c.indirect for c in below))  # fmt: skip
        for tail in (depth(t) for t in sorted(f.tail_calls)):
            if tail.depth > here.depth:
                here = Chain(tail.depth, tail.path, here.indirect or tail.indirect)
            elif tail.indirect:
                here = Chain(here.depth, here.path, True)
        visiting.discard(name)
        known[name] = here
        return here

    return depth(starts[0])


def main() -> None:
    chain = worst_chain(Path(sys.argv[1]), sys.argv[2])
    print(f"{chain.depth} B{' (an indirect call not followed)' if chain.indirect else ''}")
    for name, frame in chain.path:
        print(f"{frame:6d}  {name[:120]}")


if __name__ == "__main__":
    main()
