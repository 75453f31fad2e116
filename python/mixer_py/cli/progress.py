"""The one-line progress bar of the long commands (`sweep`, `sim --scenario`, `sim
--monte-carlo`): on stderr, and only when stderr is a terminal, so that pipes and captured
output stay clean; no dependency (a carriage return redraws the line)."""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager

Progress = Callable[[float, float], None]  # (done, total)


def progress_bar(label: str, unit: str = "", width: int = 30) -> Progress:
    """show(done, total): `mixer-py LABEL [###...] done/total UNIT (pct %)`."""

    def show(done: float, total: float) -> None:
        share = min(max(done / total, 0.0), 1.0) if total > 0 else 1.0
        filled = int(width * share)
        bar = "#" * filled + "." * (width - filled)
        print(f"\rmixer-py {label} [{bar}] {done:g}/{total:g}{unit} ({100 * share:.0f} %)",
              end="", file=sys.stderr, flush=True)  # fmt: skip

    return show


@contextmanager
def terminal_progress(label: str, unit: str = "") -> Iterator[Progress | None]:
    """The bar on a terminal, else None; the line is cleared when the block ends."""
    if not sys.stderr.isatty():
        yield None
        return
    try:
        yield progress_bar(label, unit)
    finally:
        print("\r\033[K", end="", file=sys.stderr, flush=True)
