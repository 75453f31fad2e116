"""Prints the "Results" table of docs/simulation.md: every scenario flown once with each
mixer, on the airframes the table lists. Usage: python3 tools/scenario_table.py"""

from __future__ import annotations

from pathlib import Path

from mixer_py.sim.loop import run_closed_loop
from mixer_py.sim.metrics import metrics, step_responses
from mixer_py.sim.scenarios import SCENARIOS, scenario

AIRFRAMES = Path(__file__).resolve().parents[1] / "airframes"
EXTRA = {"hover": ("quad_x", "octa_x", "nfx6"), "motor_stop": ("octa_x",)}
MIXERS = ("prioritized", "px4", "clip")  # the default first
HEAD = ("| scenario | airframe | mixer | status | roll/pitch err RMS / peak (deg) | yaw err RMS "
        "(deg) | pos. err final (m) | alt. loss (m) | sat. time (s) | energy (kJ) | attitude "
        "held | altitude held | step Ts (s) / overshoot |")  # fmt: skip


def row(name: str, airframe: str | None, mixer: str) -> str:
    path = None if airframe is None else AIRFRAMES / f"{airframe}.toml"
    result = run_closed_loop(scenario(name, path, mixer))
    m = metrics(result)
    steps = step_responses(result)
    step = " ".join(f"{'never' if s.settle_time is None else f'{s.settle_time:.2f}'} / "
                    f"{s.overshoot_pct:.1f} %" for s in steps) or "-"  # fmt: skip
    return (f"| {name} | {result.airframe.name} | {mixer} | {result.status.name} | "
            f"{m.roll_pitch_error_rms_deg:.2f} / {m.roll_pitch_error_peak_deg:.2f} | "
            f"{m.yaw_error_rms_deg:.2f} | {m.position_error_final:.4f} | {m.altitude_loss:.3f} | "
            f"{m.saturation_time:.3f} | {m.energy / 1000:.2f} | "
            f"{'yes' if m.attitude_held else 'no'} | {'yes' if m.altitude_held else 'no'} | "
            f"{step} |")  # fmt: skip


def main() -> None:
    print(HEAD)
    print("|" + "---|" * HEAD.count(" | ") + "---|")
    for name in SCENARIOS:
        for airframe in (None, *EXTRA.get(name, ())):
            for mixer in MIXERS:
                print(row(name, airframe, mixer))


if __name__ == "__main__":
    main()
