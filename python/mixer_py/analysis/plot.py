"""The `analyze --plot` figure: slices of the attainable set at level hover, for the
intact frame and after each single rotor failure (matplotlib, mixer_py.common.plotting).
`mixer-py plot` draws the same slices under the airframe's views (frame_plot)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..airframe import Airframe
from ..common.plotting import pyplot, save_figure
from .actuators import actuators
from .slices import slice_polygon

Panel = tuple[tuple[str, str], tuple[str, ...], str]
PANELS: tuple[Panel, ...] = (
    (("tau_x", "tau_y"), ("tau_z",), "roll and pitch torque at level hover, zero yaw"),
    (("fz", "tau_z"), (), "thrust and yaw torque, zero roll and pitch torque"),
)


def _fixed(weight: float, axes: tuple[str, str], extra_zero: tuple[str, ...]) -> dict[str, float]:
    fixed = {"fx": 0.0, "fy": 0.0}
    if "fz" not in axes:
        fixed["fz"] = weight
    fixed.update({name: 0.0 for name in ("tau_x", "tau_y", *extra_zero) if name not in axes})
    return fixed


def draw_slices(airframe: Airframe, panels: Sequence[Any], specs: Sequence[Panel]) -> None:
    """Draw each slice spec into its matplotlib axes; the airframe must have a body."""
    assert airframe.body is not None
    weight = airframe.body.weight
    cases: list[tuple[str, tuple[int, ...], dict[str, Any]]] = [("intact", (), {"lw": 2.5})]
    cases += [(f"without {n}", (i,), {"lw": 1.0}) for i, n in enumerate(airframe.rotor_names)]
    for panel, (axes, extra_zero, title) in zip(panels, specs, strict=True):
        for label, failed, style in cases:
            polygon = slice_polygon(actuators(airframe, failed), axes,
                                    _fixed(weight, axes, extra_zero))  # fmt: skip
            if polygon is not None:
                closed = [*polygon, polygon[0]]
                panel.plot([p[0] for p in closed], [p[1] for p in closed], label=label, **style)
        if "fz" in axes:
            panel.axvline(weight, color="k", ls=":", label="weight m g")
        panel.plot([0.0], [0.0], "k+")
        panel.set_xlabel(f"{axes[0]} [{'N' if axes[0] == 'fz' else 'N*m'}]")
        panel.set_ylabel(f"{axes[1]} [N*m]")
        panel.set_title(title, fontsize=10)
        panel.grid(True, alpha=0.3)
    panels[-1].legend(fontsize=7, loc="best")


def plot_analysis(airframe: Airframe, output: str | Path) -> None:
    """Write the figure (PNG or SVG by output's suffix); ValueError without a body."""
    if airframe.body is None:
        raise ValueError(f"{airframe.source_file}: --plot needs a body (the weight to hover)")
    plt = pyplot()
    figure, panels = plt.subplots(1, 2, figsize=(11, 5))
    draw_slices(airframe, list(panels), PANELS)
    figure.suptitle(f"{airframe.name}: attainable set slices (body FLU)")
    figure.tight_layout()
    save_figure(figure, output)
