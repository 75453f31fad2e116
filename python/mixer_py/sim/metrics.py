"""Metrics of a closed-loop run (definitions: docs/simulation.md, "Metrics").

Attitude error: the tilt error is the angle between the body z axis and the desired one
(roll and pitch together); the yaw error is the rotation about z left once the tilt is
corrected (PX4's reduced attitude). Position error: against the position setpoint, the
altitude only while an attitude is flown. "Held": inside the band (HOLD_BAND_DEG for tilt
and yaw, HOLD_BAND_ALTITUDE for the altitude) over the window from the scenario's
hold_from to the end of a completed run. "Departed": the run did not complete, or the body
tilted beyond DEPARTURE_TILT_DEG. Battery (airframes with a [battery]; None without): the
state of charge and terminal voltage at the end, the lowest voltage, and the reachable
omega_max at the end (sim/flight_battery.py). JSON keys are stable (METRIC_KEYS).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from ..airframe import Vector
from .energy import rotor_efficiency, run_energy
from .loop import ClosedLoopResult, ExitStatus

HOLD_BAND_DEG = 5.0  # tilt and yaw error band of "held"
HOLD_BAND_ALTITUDE = 1.0  # m, altitude error band of "altitude held"
DEPARTURE_TILT_DEG = 45.0  # body tilt beyond which a run departed (the controller asks <= 35)
SETTLE_BAND = 0.02  # of the step size, for the settling time


@dataclass(frozen=True)
class StepResponse:
    """An attitude-mode step of `axis` ("roll" or "pitch") at `time` s to `target_deg`:
    settling time (s after the step, into +-2 % of the step for good; None: never) and
    overshoot in % of the step size."""

    axis: str
    time: float
    target_deg: float
    settle_time: float | None
    overshoot_pct: float


@dataclass(frozen=True)
class Metrics:
    """Angles in deg, lengths in m, times in s, energy in J, power in W, voltage in V,
    omega_max in rad/s (the largest rotor's)."""

    roll_pitch_error_rms_deg: float
    roll_pitch_error_peak_deg: float
    yaw_error_rms_deg: float
    yaw_error_peak_deg: float
    position_error_final: float
    position_error_rms: float
    position_error_peak_held: float | None
    altitude_loss: float
    max_tilt_deg: float
    saturation_time: float
    energy: float
    mean_power: float
    tilt_held: bool
    heading_held: bool
    attitude_held: bool
    altitude_held: bool
    departed: bool
    battery_charge_final: float | None = None
    battery_voltage_final: float | None = None
    battery_voltage_min: float | None = None
    omega_max_final: float | None = None


METRIC_KEYS = tuple(Metrics.__dataclass_fields__)
BATTERY_KEYS = METRIC_KEYS[-4:]  # None without a [battery]: left out of the text


def _qmul(a: Vector, b: Vector) -> Vector:
    """Hamilton products of K x 4 quaternion arrays."""
    aw, ax, ay, az = a.T
    bw, bx, by, bz = b.T
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw],
                    axis=1)  # fmt: skip


def _body_z(q: Vector) -> Vector:
    w, x, y, z = q.T
    return np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], axis=1)


def attitude_errors(q: Vector, desired: Vector) -> tuple[Vector, Vector]:
    """Tilt error (K, rad, >= 0) and yaw error (K, rad, in [-pi, pi]) of q against desired."""
    z, zd = _body_z(q), _body_z(desired)
    cosine = np.clip(np.sum(z * zd, axis=1), -1.0, 1.0)
    tilt = np.arccos(cosine)
    arc = np.concatenate([(1.0 + cosine)[:, None], np.cross(z, zd)], axis=1)
    arc /= np.maximum(np.linalg.norm(arc, axis=1), 1e-12)[:, None]
    reduced = _qmul(arc, q)
    mix = _qmul(reduced * np.array([1.0, -1.0, -1.0, -1.0]), desired)
    yaw = 2.0 * np.arctan2(mix[:, 3], mix[:, 0])
    return tilt, (yaw + math.pi) % (2.0 * math.pi) - math.pi


def _rms(values: Vector) -> float:
    return float(np.sqrt(np.mean(values**2))) if values.size else 0.0


def _peak(values: Vector) -> float:
    return float(np.max(np.abs(values))) if values.size else 0.0


def _altitude_floor(result: ClosedLoopResult) -> Vector:
    """Per sample: the lower of the altitude setpoint and the altitude when it was given."""
    z_set, z = result.position_setpoint[:, 2], result.position[:, 2]
    changes = np.flatnonzero(np.diff(z_set, prepend=np.nan) != 0.0)
    floor = z_set.copy()
    for start, end in zip(changes, [*changes[1:], len(z)], strict=True):
        floor[start:end] = min(z_set[start], z[start])
    return floor


def metrics(result: ClosedLoopResult, efficiency: float | None = None) -> Metrics:
    """The metrics of a run (definitions: module docstring and docs/simulation.md)."""
    times, dt = result.times, 1.0 / result.scenario.rate
    tilt, yaw = attitude_errors(result.quaternion, result.desired_attitude)
    error = result.position - result.position_setpoint
    error[result.attitude_mode, :2] = 0.0
    distance = np.linalg.norm(error, axis=1)
    held = times >= result.scenario.hold_from
    completed = result.status is ExitStatus.COMPLETED and bool(held.any())
    band = math.radians(HOLD_BAND_DEG)
    k_tau = np.array([r.k_tau for r in result.airframe.rotors])
    each = rotor_efficiency(result.airframe, efficiency)  # None: the airframe's, else 0.8
    energy = run_energy(times, result.rotor_speed, k_tau, each) if len(times) > 1 else 0.0
    duration = float(times[-1] - times[0]) if len(times) > 1 else 0.0
    tilt_held = completed and _peak(tilt[held]) <= band
    heading_held = completed and _peak(yaw[held]) <= band
    altitude_error = result.position[:, 2] - result.position_setpoint[:, 2]
    altitude_held = completed and _peak(altitude_error[held]) <= HOLD_BAND_ALTITUDE
    max_tilt = math.degrees(_peak(np.arccos(np.clip(_body_z(result.quaternion)[:, 2], -1, 1))))
    departed = result.status is not ExitStatus.COMPLETED or max_tilt > DEPARTURE_TILT_DEG
    return Metrics(
        math.degrees(_rms(tilt)), math.degrees(_peak(tilt)), math.degrees(_rms(yaw)),
        math.degrees(_peak(yaw)), float(distance[-1]), _rms(distance),
        _peak(distance[held]) if held.any() else None,
        max(0.0, float(np.max(_altitude_floor(result) - result.position[:, 2]))), max_tilt,
        float(np.count_nonzero(np.any(result.saturation != 0, axis=1))) * dt,
        energy, energy / duration if duration > 0 else 0.0,
        tilt_held, heading_held, tilt_held and heading_held, altitude_held, departed,
        *_battery(result),
    )  # fmt: skip


def _battery(result: ClosedLoopResult) -> tuple[float | None, ...]:
    """Final charge and voltage, lowest voltage, final reachable omega_max; Nones."""
    if result.battery is None or not len(result.battery):
        return (None, None, None, None)
    charge, voltage, scale = result.battery[-1]
    top = max(r.omega_max for r in result.airframe.rotors)
    return (float(charge), float(voltage), float(np.min(result.battery[:, 1])),
            float(scale) * top)  # fmt: skip


def step_responses(result: ClosedLoopResult) -> list[StepResponse]:
    """Settling time and overshoot of every roll or pitch change of an attitude setpoint."""
    euler = np.degrees(result.euler)
    changes = result.scenario.setpoints
    responses = []
    for k, change in enumerate(changes):
        before = changes[k - 1].attitude_deg if k > 0 else None
        if change.attitude_deg is None:
            continue
        start = (0.0, 0.0) if before is None else before
        end_time = changes[k + 1].time if k + 1 < len(changes) else math.inf
        window = (result.times >= change.time) & (result.times < end_time)
        for axis, index in (("roll", 0), ("pitch", 1)):
            size = change.attitude_deg[index] - start[index]
            if size != 0.0 and window.any():
                responses.append(_step(result.times[window] - change.time,
                                       euler[window, index], axis, change.time,
                                       change.attitude_deg[index], size))  # fmt: skip
    return responses


def _step(t: Vector, signal: Vector, axis: str, time: float, target: float, size: float) -> (
    StepResponse):  # fmt: skip
    outside = np.flatnonzero(np.abs(signal - target) > SETTLE_BAND * abs(size))
    settle = None if outside.size and outside[-1] == len(t) - 1 else (
        float(t[outside[-1] + 1]) if outside.size else 0.0)  # fmt: skip
    overshoot = max(0.0, float(np.max((signal - target) * math.copysign(1.0, size))))
    return StepResponse(axis, time, target, settle, 100.0 * overshoot / abs(size))


def flown(result: ClosedLoopResult) -> float:
    """Seconds flown: the whole duration, or up to the sample that ended the run."""
    if result.status is ExitStatus.COMPLETED:
        return len(result.times) / result.scenario.rate
    return float(result.times[-1])


def report(result: ClosedLoopResult, efficiency: float | None = None) -> dict[str, Any]:
    """What `mixer-py sim --scenario --json` prints (keys: docs/simulation.md)."""
    s = result.scenario
    return {
        "scenario": s.name,
        "description": s.description,
        "airframe": result.airframe.name,
        "airframe_file": s.airframe,
        "algorithm": s.algorithm,
        "rate": s.rate,
        "duration": s.duration,
        "wind": s.wind.summary(),
        "flown": flown(result),
        "status": result.status.name,
        "status_text": result.status.value,
        "metrics": asdict(metrics(result, efficiency)),
        "steps": [asdict(r) for r in step_responses(result)],
    }


def report_text(report: dict[str, Any]) -> str:
    """The readable form of `report`."""
    head = f"{report['scenario']} on {report['airframe']} ({report['algorithm']}, "
    lines = [head + f"{report['rate']:g} Hz): {report['status_text']} at {report['flown']:.3f} s"]
    lines += [f"  {key:<26} {value:.6g}" if isinstance(value, float) else
              f"  {key:<26} {value}" for key, value in report["metrics"].items()
              if value is not None or key not in BATTERY_KEYS]  # fmt: skip
    for step in report["steps"]:
        settle = "never" if step["settle_time"] is None else f"{step['settle_time']:.3f} s"
        lines.append(f"  step {step['axis']} to {step['target_deg']:g} deg at {step['time']:g} s:"
                     f" settles in {settle}, overshoot {step['overshoot_pct']:.1f} %")  # fmt: skip
    return "\n".join(lines)
