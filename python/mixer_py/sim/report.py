"""Reports of `mixer-py sim` and `mixer-py energy`: JSON-ready dicts (stable keys, SI units,
listed in docs/simulation.md), their text form and the trajectory CSV."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

from ..airframe import Airframe, Vector
from .energy import Battery, HoverPower, rotor_efficiency, run_energy, shaft_power
from .energy_report import drain_lines, pack_report
from .open_loop import Trajectory
from .rotation import euler_from_quaternion, quaternion_from_euler


def _quaternions(trajectory: Trajectory) -> Vector:
    if trajectory.attitude.shape[1] == 4:
        return trajectory.attitude
    return np.array([quaternion_from_euler(e) for e in trajectory.attitude])


def sim_report(
    airframe: Airframe, trajectory: Trajectory, settings: dict[str, Any],
    efficiency: float | None = None,
) -> dict[str, Any]:  # fmt: skip
    """What `mixer-py sim --json` prints: the settings, the final state and a summary."""
    final, final_q = trajectory.final, _quaternions(trajectory)[-1]
    return {
        "airframe": airframe.name,
        "rotor_names": airframe.rotor_names,
        **settings,
        "steps": len(trajectory.times) - 1,
        "final": {
            "time": float(trajectory.times[-1]),
            "position": final.position.tolist(),
            "velocity": final.velocity.tolist(),
            "quaternion": final_q.tolist(),
            "euler_deg": np.degrees(euler_from_quaternion(final_q)).tolist(),
            "angular_velocity": final.angular_velocity.tolist(),
            "rotor_speed": final.rotor_speed.tolist(),
        },
        "summary": _summary(airframe, trajectory, efficiency),
    }


def _summary(airframe: Airframe, trajectory: Trajectory, efficiency: float | None) -> (
        dict[str, Any]):  # fmt: skip
    q = _quaternions(trajectory)
    # the tilt is the angle between body z and earth z: R_world_body[2, 2] = cos(tilt)
    cos_tilt = np.clip(1.0 - 2.0 * (q[:, 1] ** 2 + q[:, 2] ** 2), -1.0, 1.0)
    k_tau = np.array([r.k_tau for r in airframe.rotors])
    times, position = trajectory.times, trajectory.position
    each = rotor_efficiency(airframe, efficiency)  # None: the airframe's, else 0.8
    electrical = run_energy(times, trajectory.rotor_speed, k_tau, each)
    duration = float(times[-1] - times[0])
    return {
        "duration": duration,
        "altitude_change": float(position[-1, 2] - position[0, 2]),
        "min_altitude": float(position[:, 2].min()),
        "max_altitude": float(position[:, 2].max()),
        "max_displacement": float(np.linalg.norm(position - position[0], axis=1).max()),
        "max_speed": float(np.linalg.norm(trajectory.velocity, axis=1).max()),
        "max_tilt_deg": float(np.degrees(np.arccos(cos_tilt)).max()),
        "max_angular_rate": float(np.linalg.norm(trajectory.angular_velocity, axis=1).max()),
        "efficiency": float(each[0]) if np.all(each == each[0]) else each.tolist(),
        "electrical_energy": electrical,
        "mean_electrical_power": electrical / duration if duration > 0 else 0.0,
        "final_shaft_power": float(shaft_power(k_tau, trajectory.final.rotor_speed).sum()),
    }


def sim_text(report: dict[str, Any]) -> str:
    """The readable summary printed by `mixer-py sim`."""
    final, summary = report["final"], report["summary"]

    def vector(values: list[float], digits: int = 6) -> str:
        return "[" + ", ".join(f"{v:.{digits}g}" for v in values) + "]"

    return "\n".join(
        [
            f"{report['airframe']}: open loop, {report['steps']} steps of {report['dt']:g} s "
            f"({report['attitude']} attitude, {report['engine']} engine)",
            f"  final time        {final['time']:.6g} s",
            f"  position          {vector(final['position'])} m (earth, z up)",
            f"  velocity          {vector(final['velocity'])} m/s",
            f"  roll, pitch, yaw  {vector(final['euler_deg'])} deg",
            f"  body rate p, q, r {vector(final['angular_velocity'])} rad/s",
            f"  rotor speeds      {vector(final['rotor_speed'])} rad/s",
            f"  altitude change   {summary['altitude_change']:.6g} m "
            f"(min {summary['min_altitude']:.6g}, max {summary['max_altitude']:.6g})",
            f"  max displacement  {summary['max_displacement']:.6g} m; "
            f"max tilt {summary['max_tilt_deg']:.4g} deg",
            f"  energy            {summary['electrical_energy']:.6g} J electrical "
            f"(efficiency {_efficiency(summary['efficiency'])}; "
            f"mean {summary['mean_electrical_power']:.4g} W)",
        ]
    )


def _efficiency(value: float | list[float]) -> str:
    return ", ".join(f"{v:g}" for v in value) if isinstance(value, list) else f"{value:g}"


def write_trajectory_csv(path: str | Path, airframe: Airframe, trajectory: Trajectory) -> None:
    """One row per sample: t, position, velocity, quaternion, Euler angles (rad), body rate,
    rotor speeds (omega_<rotor name>), SI units."""
    quaternions = _quaternions(trajectory)
    euler = np.array([euler_from_quaternion(q) for q in quaternions])
    header = ["t", "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "roll", "pitch",
              "yaw", "p", "q", "r"]  # fmt: skip
    header += [f"omega_{name}" for name in airframe.rotor_names]
    table = np.column_stack(
        [trajectory.times, trajectory.position, trajectory.velocity, quaternions, euler,
         trajectory.angular_velocity, trajectory.rotor_speed]
    )  # fmt: skip
    with Path(path).open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows([repr(float(v)) for v in row] for row in table)


def energy_report(
    powers: list[tuple[Airframe, HoverPower]], radius: float | None, battery: Battery | None
) -> dict[str, Any]:
    """What `mixer-py energy --json` prints: the inputs and one entry per airframe."""
    return {
        "radius": radius,
        "battery": None if battery is None else {
            "capacity_mah": battery.capacity_mah, "voltage": battery.voltage,
            "usable_fraction": battery.usable_fraction, "usable_energy": battery.usable_energy,
        },
        "airframes": [
            {"name": airframe.name, "source_file": airframe.source_file,
             "hover_speed": p.speed, "hover_throttle": p.throttle, "hover_command": p.command,
             "shaft_power": p.shaft_power, "electrical_power": p.electrical_power,
             "efficiency": p.efficiency, "ideal_power": p.ideal_power,
             "figure_of_merit": p.figure_of_merit, "endurance": p.endurance,
             "thrust_to_weight": p.thrust_to_weight, "radius": p.radius,
             "pack": pack_report(airframe, p)}
            for airframe, p in powers
        ],
    }  # fmt: skip


def energy_text(report: dict[str, Any]) -> str:
    """The comparison table printed by `mixer-py energy`."""

    def cell(value: float | None, scale: float = 1.0, digits: int = 1) -> str:
        return "-" if value is None else f"{value * scale:.{digits}f}"

    lines = [
        f"{'airframe':<12}{'throttle %':>11}{'command':>9}{'shaft W':>9}{'elec. W':>9}"
        f"{'endur. min':>11}{'T/W':>7}{'FoM':>6}"
    ]
    for a in report["airframes"]:
        lines.append(
            f"{a['name']:<12}{cell(max(a['hover_throttle']), 100):>11}"
            f"{cell(max(a['hover_command']), 1, 3):>9}{cell(a['shaft_power']):>9}"
            f"{cell(a['electrical_power']):>9}{cell(a['endurance'], 1 / 60):>11}"
            f"{cell(a['thrust_to_weight'], 1, 2):>7}{cell(a['figure_of_merit'], 1, 2):>6}"
        )
    lines += drain_lines(report["airframes"])
    lines.append(
        "hover at level attitude; throttle = speed / omega_max and command = motor command y "
        "(largest rotor); shaft power k_tau |omega|^3; electrical = shaft / efficiency"
    )
    return "\n".join(lines)
