"""Can the closed loop fly this airframe? Checks of the set-up's derived quantities.

The reader has checked each value (positive, finite, positive-definite inertia); here the
values are judged together, against the loop's own time and envelope scales (sim/loop.py):
a plant step h (s), the flight envelope V (m/s) and W (rad/s) at which a run is declared
diverged, and the longest run T (s). The physics, not magic numbers, set the limits:

- a body whose full-authority acceleration would carry it past the envelope within one plant
  step (a_max h > V, alpha_max h > W) cannot be resolved by any step or controller of the
  loop (a real multirotor: a_max ~ 10-100 m/s^2, alpha_max ~ 10-1000 rad/s^2, far below
  V / h = W / h = 1e5); this is where a mass or an inertia of 1e-200 is refused, before
  the controller's forces underflow and its inverse inertia overflows;
- a weight above the rotors' summed full thrust cannot start hovering (mass 1e200);
- a body that could not turn by 1 rad at full torque, or a position loop (bandwidth
  0.3 / (32 tau) from ControllerGains) that could not settle, within the longest run;
- rotor momentum and spin-up (eq. 14): the gyroscopic coupling J_TP omega_max / I_min must
  be resolved by the step (times h below 1), and the reaction torque of a motor lag tau
  shorter than the step, sampled by RK4 at full strength, must not kick the body rate past
  W in one step (J_TP omega_max h / (tau I_min) <= W);
- aerodynamics (docs/simulation.md): no drag or lift term may have a time constant at the
  envelope speed shorter than the step (c_D V / m, sum k_d omega_max / m, ... times h <= 1).
Each refusal is one AirframeError naming the file, the rotor and the key.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..airframe import Airframe, Rotor
from ..common.errors import AirframeError

TERMS = {"k_d": "rotor drag", "k_z": "induced inflow", "k_h": "translational lift",
         "k_flap": "flapping moment"}  # fmt: skip


class LoopScales(NamedTuple):
    """step: the largest plant step (s); speed, rate: the flight envelope (m/s, rad/s);
    longest: the longest run (s)."""

    step: float
    speed: float
    rate: float
    longest: float


def _top_squared(rotor: Rotor) -> float:
    """The largest squared speed (rad/s)^2 either way."""
    top = max(abs(rotor.omega_min), rotor.omega_max)
    return top * top


def _rotor_error(airframe: Airframe, index: int, key: str, message: str) -> AirframeError:
    rotor = airframe.rotors[index]
    return AirframeError(airframe.source_label, message, key=key, rotor_index=index + 1,
                         rotor_name=rotor.name)  # fmt: skip


def check_flyable(airframe: Airframe, scales: LoopScales) -> None:
    """Raise AirframeError unless the loop can fly the airframe (see the module text)."""
    body, path, h = airframe.body, airframe.source_label, scales.step
    if body is None:
        raise AirframeError(path, "no body (mass and inertia): cannot fly; give --body FILE")
    rotors = airframe.rotors
    thrust = sum(r.k_f * _top_squared(r) for r in rotors)  # N, all rotors at full speed
    acceleration = thrust / body.mass
    if acceleration * h > scales.speed:
        raise AirframeError(path, f"the full thrust {thrust:.3g} N accelerates the "
                            f"{body.mass:.3g} kg body at {acceleration:.3g} m/s^2: past the "
                            f"envelope ({scales.speed:g} m/s) within one {h:g} s plant step",
                            key="body.mass")  # fmt: skip
    if body.weight > thrust:
        raise AirframeError(path, f"the weight {body.weight:.3g} N exceeds the rotors' full "
                            f"thrust {thrust:.3g} N: cannot start hovering",
                            key="body.mass")  # fmt: skip
    _check_rotation(airframe, scales)
    _check_rotor_momentum(airframe, scales)
    _check_aerodynamics(airframe, scales)


def _inertia_axis(airframe: Airframe, which: int = 0) -> tuple[float, str]:
    """A principal moment (kg m^2; 0: the least, -1: the largest) and the diagonal key
    nearest to its axis."""
    assert airframe.body is not None
    values, vectors = np.linalg.eigh(airframe.body.inertia)
    axis = int(np.argmax(np.abs(vectors[:, which])))
    return float(values[which]), f"body.{('Ixx', 'Iyy', 'Izz')[axis]}"


def _check_rotation(airframe: Airframe, scales: LoopScales) -> None:
    """Full torque (an upper bound: every rotor's |r x n| k_f + k_tau at full speed) over
    the least and the largest principal moment."""
    assert airframe.body is not None
    torque = sum((float(np.linalg.norm(np.cross(r.position, r.axis))) * r.k_f + r.k_tau)
                 * _top_squared(r) for r in airframe.rotors)  # fmt: skip
    least, key = _inertia_axis(airframe)
    alpha = torque / least
    if alpha * scales.step > scales.rate:
        raise AirframeError(airframe.source_label, f"the full torque {torque:.3g} N m turns the "
                            f"least moment of inertia {least:.3g} kg m^2 at {alpha:.3g} rad/s^2: "
                            f"past the envelope ({scales.rate:g} rad/s) within one "
                            f"{scales.step:g} s plant step", key=key)  # fmt: skip
    largest, key = _inertia_axis(airframe, -1)
    turn = math.sqrt(2.0 * largest / torque) if torque > 0.0 else math.inf  # s, 1 rad
    if turn > scales.longest:
        raise AirframeError(airframe.source_label, f"the full torque {torque:.3g} N m turns the "
                            f"moment of inertia {largest:.3g} kg m^2 by 1 rad in {turn:.3g} s: "
                            f"longer than the longest run ({scales.longest:g} s)",
                            key=key)  # fmt: skip


def _check_rotor_momentum(airframe: Airframe, scales: LoopScales) -> None:
    least, _ = _inertia_axis(airframe)
    h = scales.step
    momenta = [r.J_TP * math.sqrt(_top_squared(r)) for r in airframe.rotors]  # kg m^2/s
    if sum(momenta) * h / least > 1.0:
        index = int(np.argmax(momenta))
        raise _rotor_error(airframe, index, "J_TP", f"the rotors' angular momentum "
                           f"{sum(momenta):.3g} kg m^2/s couples the body axes at "
                           f"{sum(momenta) / least:.3g} rad/s: faster than one {h:g} s plant "
                           "step resolves")  # fmt: skip
    for index, (rotor, momentum) in enumerate(zip(airframe.rotors, momenta, strict=True)):
        tau = rotor.motor_time_constant
        if tau > 0.0 and momentum * h / (tau * least) > scales.rate:
            raise _rotor_error(airframe, index, "motor_time_constant", f"{tau:.3g} s: the "
                               f"spin-up reaction torque would kick the body rate past the "
                               f"envelope ({scales.rate:g} rad/s) in one {h:g} s plant step; "
                               "give 0 for an instantaneous motor")  # fmt: skip
        bandwidth = 0.3 / tau / 32.0 if tau > 0.0 else math.inf  # the position loop, 1/s
        if 1.0 / bandwidth > scales.longest:
            raise _rotor_error(airframe, index, "motor_time_constant", f"{tau:.3g} s: the "
                               f"position loop (bandwidth 0.3 / (32 tau) = {bandwidth:.3g} "
                               f"1/s) would not settle within the longest run "
                               f"({scales.longest:g} s)")  # fmt: skip


def _check_aerodynamics(airframe: Airframe, scales: LoopScales) -> None:
    """Each drag or lift term's rate at the envelope speed V, times the step, <= 1."""
    body = airframe.body
    assert body is not None
    v, h, rotors = scales.speed, scales.step, airframe.rotors
    for key, c_d in (("c_Dx", body.c_Dx), ("c_Dy", body.c_Dy), ("c_Dz", body.c_Dz)):
        if c_d * v / body.mass * h > 1.0:
            raise AirframeError(airframe.source_label, f"{c_d:.3g} N/(m/s)^2: the drag's time "
                                f"constant at {v:g} m/s is shorter than one {h:g} s plant step",
                                key=f"body.{key}")  # fmt: skip
    least, _ = _inertia_axis(airframe)
    speeds = [math.sqrt(_top_squared(r)) for r in rotors]
    terms = {
        "k_d": ([r.k_d * w for r, w in zip(rotors, speeds, strict=True)], body.mass),
        "k_z": ([r.k_z * w for r, w in zip(rotors, speeds, strict=True)], body.mass),
        "k_h": ([r.k_h * v for r in rotors], body.mass),
        # a moment: the body rate it adds in one step, over the envelope rate
        "k_flap": (
            [r.k_flap * w * v / scales.rate for r, w in zip(rotors, speeds, strict=True)],
            least,
        ),
    }
    for key, (rates, inertia) in terms.items():
        if sum(rates) / inertia * h > 1.0:
            raise _rotor_error(airframe, int(np.argmax(rates)), key, f"the {TERMS[key]}'s "
                               f"time constant at {v:g} m/s is shorter than one {h:g} s plant "
                               "step")  # fmt: skip
