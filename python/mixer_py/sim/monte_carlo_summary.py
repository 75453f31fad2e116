"""What a batch of Monte-Carlo runs (monte_carlo.py) comes to: per numeric metric its
percentiles (numpy's, linear interpolation) over the runs where it exists, per boolean
metric how many runs had it, and how the runs ended; the readable form and the figure of
`mixer-py sim --monte-carlo` (docs/simulation.md, "Monte-Carlo runs")."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..common.plotting import pyplot, save_figure

PERCENTILES = (5, 50, 95)
# The metrics the figure shows (one box each): attitude, position, the vehicle's effort.
PLOTTED = {"roll_pitch_error_peak_deg": "deg", "yaw_error_peak_deg": "deg",
           "position_error_rms": "m", "altitude_loss": "m", "max_tilt_deg": "deg",
           "saturation_time": "s"}  # fmt: skip


def values(runs: Sequence[dict[str, Any]], key: str) -> list[float]:
    """Metric `key` of every run where it is a finite number (not None, not a boolean)."""
    found = [run["metrics"][key] for run in runs]
    numbers = [v for v in found if isinstance(v, int | float) and not isinstance(v, bool)]
    return [float(v) for v in numbers if np.isfinite(v)]


def summary(runs: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """percentiles: metric -> {"p5", "p50", "p95", "runs"} (None where no run has it);
    counts: boolean metric -> {"runs": how many true, "share": of all runs}; status: how
    the runs ended (ExitStatus names) -> count."""
    keys = list(runs[0]["metrics"]) if runs else []
    booleans = [k for k in keys if all(isinstance(r["metrics"][k], bool) for r in runs)]
    percentiles: dict[str, Any] = {}
    for key in (k for k in keys if k not in booleans):
        found = values(runs, key)
        points = np.percentile(found, PERCENTILES).tolist() if found else [None] * 3
        percentiles[key] = {f"p{p}": v for p, v in zip(PERCENTILES, points, strict=True)}
        percentiles[key]["runs"] = len(found)
    counts = {}
    for key in booleans:
        true = sum(1 for r in runs if r["metrics"][key])
        counts[key] = {"runs": true, "share": true / len(runs)}
    return {"percentiles": percentiles, "counts": counts,
            "status": dict(sorted(Counter(r["status"] for r in runs).items()))}  # fmt: skip


def summary_text(report: dict[str, Any]) -> str:
    """The readable form of `mixer-py sim --monte-carlo`'s report."""
    lines = [f"{report['scenario']} on {report['airframe']} ({report['algorithm']}, "
             f"{report['rate']:g} Hz): {report['runs']} runs, seed {report['seed']}",
             "  " + ", ".join(f"{k} {v}" for k, v in report["status"].items()),
             f"  {'metric':<26} {'p5':>11} {'p50':>11} {'p95':>11}"]  # fmt: skip
    for key, p in report["percentiles"].items():
        shown = ["n/a" if p[f"p{q}"] is None else f"{p[f'p{q}']:.4g}" for q in PERCENTILES]
        lines.append(f"  {key:<26} {shown[0]:>11} {shown[1]:>11} {shown[2]:>11}")
    for key, c in report["counts"].items():
        lines.append(f"  {key:<26} {c['runs']} of {report['runs']} ({100 * c['share']:.0f} %)")
    return "\n".join(lines)


def plot_summary(report: dict[str, Any], output: str | Path) -> None:
    """Box plots (whiskers at p5 and p95) of the PLOTTED metrics over the runs."""
    plt = pyplot()
    figure, axes = plt.subplots(2, 3, figsize=(11, 6.5))
    for ax, (key, unit) in zip(axes.flat, PLOTTED.items(), strict=True):
        found = values(report["per_run"], key)
        if found:
            ax.boxplot(found, whis=(5, 95))
        ax.set_title(key, fontsize=9)
        ax.set_ylabel(unit)
        ax.set_xticks([])
        ax.grid(True, alpha=0.3)
    held = report["counts"].get("attitude_held", {}).get("share", 0.0)
    departed = report["counts"].get("departed", {}).get("share", 0.0)
    figure.suptitle(f"{report['scenario']} on {report['airframe']}: {report['runs']} runs "
                    f"(seed {report['seed']}), attitude held {100 * held:.0f} %, departed "
                    f"{100 * departed:.0f} %", fontsize=10)  # fmt: skip
    figure.tight_layout()
    save_figure(figure, output)
