"""sim/flyable.py: the closed loop's set-up refuses bodies it cannot fly, at the limits the
loop's own scales give (plant step, envelope, longest run), and passes every shipped frame.
The CLI side (one line, exit 2, nothing written) is in tests/data/bad_inputs (sim_*)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from conftest import AIRFRAMES
from mixer_py import load_airframe
from mixer_py.common.errors import AirframeError
from mixer_py.sim.flyable import LoopScales, check_flyable
from mixer_py.sim.loop import ENVELOPE_RATE, ENVELOPE_SPEED, MAX_CYCLES, PLANT_DT, RATE_RANGE


def scales() -> LoopScales:
    """The scales sim/loop.py passes."""
    return LoopScales(PLANT_DT, ENVELOPE_SPEED, ENVELOPE_RATE, MAX_CYCLES / RATE_RANGE[1])


@pytest.mark.parametrize("path", sorted(AIRFRAMES.glob("*.toml")), ids=lambda p: p.stem)
def test_every_shipped_airframe_is_flyable(path):
    check_flyable(load_airframe(path), scales())


def bare_quad_x():
    """quad_x without aerodynamics and rotor inertia: only the limit under test can bite."""
    quad = load_airframe(AIRFRAMES / "quad_x.toml")
    assert quad.body is not None
    rotors = tuple(replace(r, k_d=0.0, k_z=0.0, k_h=0.0, J_TP=0.0) for r in quad.rotors)
    return replace(quad, rotors=rotors, body=replace(quad.body, c_Dx=0.0, c_Dy=0.0, c_Dz=0.0))


def full_thrust(airframe) -> float:
    return sum(r.k_f * max(abs(r.omega_min), r.omega_max) ** 2 for r in airframe.rotors)


def test_the_mass_limit_is_the_envelope_speed_in_one_plant_step():
    quad = bare_quad_x()
    assert quad.body is not None
    least = full_thrust(quad) * PLANT_DT / ENVELOPE_SPEED  # kg: a_max h = V
    check_flyable(replace(quad, body=replace(quad.body, mass=least * 1.001)), scales())
    with pytest.raises(AirframeError, match=r"key 'body.mass'.*past the envelope"):
        check_flyable(replace(quad, body=replace(quad.body, mass=least * 0.999)), scales())
    heaviest = full_thrust(quad) / quad.body.gravity  # kg: the weight is the full thrust
    check_flyable(replace(quad, body=replace(quad.body, mass=heaviest * 0.999)), scales())
    with pytest.raises(AirframeError, match=r"key 'body.mass'.*cannot start hovering"):
        check_flyable(replace(quad, body=replace(quad.body, mass=heaviest * 1.001)), scales())


def test_the_inertia_limits_follow_the_full_torque():
    quad = bare_quad_x()
    assert quad.body is not None
    torque = sum((np.linalg.norm(np.cross(r.position, r.axis)) * r.k_f + r.k_tau)
                 * r.omega_max**2 for r in quad.rotors)  # fmt: skip
    least = torque * PLANT_DT / ENVELOPE_RATE  # kg m^2: alpha_max h = W

    def with_iyy(value: float):
        inertia = quad.body.inertia.copy()
        inertia[1, 1] = value
        return replace(quad, body=replace(quad.body, inertia=inertia))

    check_flyable(with_iyy(least * 1.001), scales())
    with pytest.raises(AirframeError, match=r"key 'body.Iyy'.*least moment of inertia"):
        check_flyable(with_iyy(least * 0.999), scales())
    largest = torque * (MAX_CYCLES / RATE_RANGE[1]) ** 2 / 2.0  # 1 rad in the longest run
    check_flyable(with_iyy(largest * 0.999), scales())
    with pytest.raises(AirframeError, match=r"key 'body.Iyy'.*longest run"):
        check_flyable(with_iyy(largest * 1.001), scales())


def test_a_motor_lag_is_refused_only_where_the_step_cannot_resolve_its_spin_up():
    quad = load_airframe(AIRFRAMES / "quad_x.toml")
    assert quad.body is not None
    rotor = quad.rotors[0]
    least = float(np.linalg.eigvalsh(quad.body.inertia)[0])
    shortest = rotor.J_TP * rotor.omega_max * PLANT_DT / (least * ENVELOPE_RATE)  # s

    def with_tau(tau: float, j_tp: float = rotor.J_TP):
        rotors = (replace(rotor, motor_time_constant=tau, J_TP=j_tp), *quad.rotors[1:])
        return replace(quad, rotors=rotors)

    check_flyable(with_tau(shortest * 1.001), scales())
    with pytest.raises(AirframeError, match=r"rotor 1 .*key 'motor_time_constant'.*reaction"):
        check_flyable(with_tau(shortest * 0.999), scales())
    check_flyable(with_tau(1e-300, j_tp=0.0), scales())  # no rotor inertia: no reaction
    check_flyable(with_tau(0.0), scales())  # instantaneous: no lag to resolve
