"""The battery part of `mixer-py energy`'s report: the airframe's pack and its hover
point as it drains (JSON-ready, keys in docs/simulation.md), and its text lines."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

from ..airframe import Airframe
from .energy import HoverPower


def pack_report(airframe: Airframe, power: HoverPower) -> dict[str, Any] | None:
    """The pack used for the endurance (None: a constant-voltage battery, or none)."""
    pack = airframe.battery
    if pack is None or not power.drain:
        return None
    return {
        "cells": pack.cells, "capacity_mah": pack.capacity_mah,
        "internal_resistance": pack.internal_resistance, "resistance": pack.resistance,
        "usable_fraction": pack.usable_fraction, "full_voltage": pack.full_voltage,
        "endurance_limited": power.endurance_limited,
        "drain": [{"label": d.label, "hover_throttle": d.throttle,
                   **(asdict(d.battery) if d.battery is not None else {})}
                  for d in power.drain],
    }  # fmt: skip


def drain_lines(airframes: list[dict[str, Any]]) -> list[str]:
    """One line per airframe with a pack: hover throttle and voltage at full, half, empty."""
    lines = []
    for a in airframes:
        pack = a.get("pack")
        if pack is None:
            continue
        cells = [f"{d['label']} {100 * d['hover_throttle']:.1f} % at {d['voltage']:.2f} V"
                 if d["hover_throttle"] is not None else f"{d['label']} -"
                 for d in pack["drain"]]  # fmt: skip
        end = "; cut short by the sag" if pack["endurance_limited"] else ""
        lines.append(f"{a['name']}: {pack['cells']}S {pack['capacity_mah']:g} mAh, hover "
                     f"throttle of the reachable omega_max {', '.join(cells)}{end}")  # fmt: skip
    return lines
