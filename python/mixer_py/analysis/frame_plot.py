"""`mixer-py plot`: the airframe to scale, from above and from the side, and slices of its
attainable set (matplotlib, mixer_py.common.plotting).

Top view: seen from above, forward up the page and left to the left (body FLU, so the
page's x is -y and its y is x); side view: seen from the right, forward to the right, up
up. Rotor positions and axes are to scale; the disc radius is 40 % of the closest rotor
spacing (the files carry no propeller size). Spin arrows show the rotation at positive
speed seen from above; a tilted rotor's thrust axis is drawn as an arrow.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..airframe import Airframe
from ..common.plotting import pyplot, save_figure
from .plot import PANELS, draw_slices

DISC_SHARE = 0.4
TILT_TOL = 1e-6  # an axis this far from +z (in sin) counts as tilted
GREEN = "tab:green"  # thrust axes


def disc_radius(airframe: Airframe) -> float:
    """m: DISC_SHARE of the closest horizontal spacing (or of the largest arm alone)."""
    xy = np.array([r.position[:2] for r in airframe.rotors])
    gaps = [np.linalg.norm(a - b) for i, a in enumerate(xy) for b in xy[i + 1 :]]
    gaps = [g for g in gaps if g > 1e-9]
    scale = float(min(gaps)) if gaps else max(float(np.linalg.norm(xy, axis=1).max()), 0.1)
    return DISC_SHARE * scale


def _spin_arrow(axes: Any, centre: tuple[float, float], radius: float, spin: int) -> None:
    """A 300-degree arc with an arrow head: clockwise on the page for CW (spin +1)."""
    from matplotlib.patches import Arc, FancyArrowPatch

    start, sweep = 60.0, 300.0
    axes.add_patch(Arc(centre, 1.4 * radius, 1.4 * radius, theta1=start, theta2=start + sweep,
                       lw=0.8, color="0.4"))  # fmt: skip
    end = np.radians(start if spin == 1 else start + sweep)
    tip = np.radians(start - 25.0 if spin == 1 else start + sweep + 25.0)
    points = [(centre[0] + 0.7 * radius * np.cos(a), centre[1] + 0.7 * radius * np.sin(a))
              for a in (end, tip)]  # fmt: skip
    axes.add_patch(FancyArrowPatch(*points, arrowstyle="-|>", mutation_scale=8, color="0.4"))


def _top_view(axes: Any, airframe: Airframe, radius: float) -> None:
    from matplotlib.patches import Circle

    for i, rotor in enumerate(airframe.rotors):
        x, y, _ = rotor.position
        centre = (-y, x)
        colour = "tab:red" if rotor.spin == 1 else "tab:blue"
        axes.add_patch(Circle(centre, radius, fill=False, lw=1.2, color=colour))
        _spin_arrow(axes, centre, radius, rotor.spin)
        if np.hypot(rotor.axis[0], rotor.axis[1]) > TILT_TOL:
            axes.annotate("", xy=(centre[0] - 2 * radius * rotor.axis[1],
                                  centre[1] + 2 * radius * rotor.axis[0]), xytext=centre,
                          arrowprops={"arrowstyle": "->", "color": GREEN})  # fmt: skip
        tag = f"{i + 1} {rotor.name}" + (" (rev)" if rotor.reversible else "")
        axes.text(centre[0], centre[1] - 1.25 * radius, tag, ha="center", va="top", fontsize=7)
    _body_axes(axes, radius, ("x fwd", (0.0, 1.0)), ("y left", (-1.0, 0.0)))
    axes.set_title("top view (from above; red CW, blue CCW)", fontsize=10)
    axes.set_xlabel("right [m]")
    axes.set_ylabel("forward [m]")


def _side_view(axes: Any, airframe: Airframe, radius: float) -> None:
    for i, rotor in enumerate(airframe.rotors):
        x, _, z = rotor.position
        n = np.array([rotor.axis[0], rotor.axis[2]])
        n = n / np.linalg.norm(n) if np.linalg.norm(n) > TILT_TOL else np.array([0.0, 1.0])
        edge = radius * np.array([n[1], -n[0]])
        colour = "tab:red" if rotor.spin == 1 else "tab:blue"
        axes.plot([x - edge[0], x + edge[0]], [z - edge[1], z + edge[1]], color=colour, lw=2)
        tip = (x + 1.5 * radius * rotor.axis[0], z + 1.5 * radius * rotor.axis[2])
        axes.annotate("", xy=tip, xytext=(x, z), arrowprops={"arrowstyle": "->", "color": GREEN})
        axes.text(x, z - 0.3 * radius, str(i + 1), ha="center", va="top", fontsize=7)
    _body_axes(axes, radius, ("x fwd", (1.0, 0.0)), ("z up", (0.0, 1.0)))
    axes.set_title("side view (from the right; green: thrust axis)", fontsize=10)
    axes.set_xlabel("forward [m]")
    axes.set_ylabel("up [m]")


def _body_axes(axes: Any, radius: float, *arrows: tuple[str, tuple[float, float]]) -> None:
    for label, (dx, dy) in arrows:
        tip = (1.5 * radius * dx, 1.5 * radius * dy)
        axes.annotate("", xy=tip, xytext=(0.0, 0.0), arrowprops={"arrowstyle": "->"})
        axes.text(tip[0] * 1.1, tip[1] * 1.1, label, fontsize=7, ha="center", va="center")
    axes.set_aspect("equal", adjustable="datalim")
    axes.autoscale_view()
    axes.grid(True, alpha=0.3)


def plot_frame(airframe: Airframe, output: str | Path) -> None:
    """Write the figure (PNG or SVG by output's suffix)."""
    plt = pyplot()
    with_body = airframe.body is not None
    figure, grid = plt.subplots(2 if with_body else 1, 2, figsize=(11, 10 if with_body else 5),
                                squeeze=False)  # fmt: skip
    radius = disc_radius(airframe)
    _top_view(grid[0][0], airframe, radius)
    _side_view(grid[0][1], airframe, radius)
    if with_body:
        draw_slices(airframe, [grid[1][0], grid[1][1]], PANELS)
    figure.suptitle(f"{airframe.name} ({airframe.source_file})")
    figure.tight_layout()
    save_figure(figure, output)
