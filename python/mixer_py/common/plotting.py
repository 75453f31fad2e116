"""matplotlib for the `--plot` options, imported only when a plot is asked for.

matplotlib is an optional dependency (`pip install 'mixer_py[plot]'`); without it a plot
request is bad input (ValueError: one message, exit status 2), not a traceback.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import Any


def pyplot() -> ModuleType:
    """matplotlib.pyplot on the non-interactive Agg backend (files only, no display)."""
    try:
        import matplotlib
    except ImportError:
        raise ValueError("--plot needs matplotlib: pip install 'mixer_py[plot]'") from None
    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    return plt


def save_figure(figure: Any, output: str | Path) -> None:
    """Writes `figure` to `output` (format from its suffix) and closes it; an unwritable
    path is one OSError naming it (the CLI prints it and exits 2)."""
    try:
        figure.savefig(output)
    except OSError as exc:
        raise OSError(f"{output}: cannot write: {exc.strerror or exc}") from None
    finally:
        pyplot().close(figure)
