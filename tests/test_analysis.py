"""Rank, actuation class, controllable axes, hover solution and thrust-to-weight."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import AIRFRAMES, PX4_GEOMETRIES
from mixer_py import (
    actuation_class,
    allocation_matrix,
    controllable_axes,
    hover_solution,
    load_airframe,
    rank_info,
    thrust_to_weight,
)

FX6 = load_airframe(AIRFRAMES / "fx6.toml")
NFX6 = load_airframe(AIRFRAMES / "nfx6.toml")


def test_flat_and_tilted_hexarotor_classes():
    assert rank_info(allocation_matrix(FX6)).rank == 4
    assert actuation_class(4) == "underactuated"
    assert controllable_axes(allocation_matrix(FX6)) == ["fz", "tau_x", "tau_y", "tau_z"]
    assert rank_info(allocation_matrix(NFX6)).rank == 6
    assert actuation_class(6) == "fully-actuated"
    assert controllable_axes(allocation_matrix(NFX6)) == [
        "fx", "fy", "fz", "tau_x", "tau_y", "tau_z",
    ]  # fmt: skip


def test_a_pusher_adds_forward_force_to_the_controllable_axes():
    gamma = allocation_matrix(load_airframe(PX4_GEOMETRIES / "quad_x_pusher.toml"))
    assert rank_info(gamma).rank == 5
    assert controllable_axes(gamma) == ["fx", "fz", "tau_x", "tau_y", "tau_z"]


def test_rank_tolerance_is_relative_to_the_largest_singular_value():
    gamma = allocation_matrix(FX6)
    info = rank_info(gamma)
    assert info.tolerance == pytest.approx(1e-9 * info.singular_values[0])
    # scaling the matrix (other units) does not change the rank
    assert rank_info(gamma * 1e6).rank == rank_info(gamma * 1e-6).rank == 4


@pytest.mark.parametrize(("airframe", "tilt"), [(FX6, 0.0), (NFX6, 20.0)], ids=["fx6", "nfx6"])
def test_hover_of_symmetric_hexarotors_is_the_analytic_speed(airframe, tilt):
    hover = hover_solution(airframe)
    rotor = airframe.rotors[0]
    expected = math.sqrt(airframe.body.weight / (6 * rotor.k_f * math.cos(math.radians(tilt))))
    assert hover.feasible
    np.testing.assert_allclose(hover.omega, expected, rtol=1e-12)
    np.testing.assert_allclose(hover.throttle, expected / rotor.omega_max, rtol=1e-12)


ASYMMETRIC = """\
[body]
mass = {mass}
Ixx = 0.01
Iyy = 0.01
Izz = 0.02
[propulsion]
k_f = 1e-5
k_tau = 2e-7
omega_max = 900.0
reversible = {reversible}
[[rotors]]
position = [0.1, 0.2, 0.0]
spin = "CW"
[[rotors]]
position = [0.1, -0.2, 0.0]
spin = "CCW"
[[rotors]]
position = [{far}, 0.2, 0.0]
spin = "CCW"
[[rotors]]
position = [{far}, -0.2, 0.0]
spin = "CW"
"""


def _frame(write_airframe, mass=1.0, reversible="false", far=-0.3):
    text = ASYMMETRIC.format(mass=mass, reversible=reversible, far=far)
    return load_airframe(write_airframe(text, f"asym_{mass}_{reversible}_{far}.toml"))


def test_hover_of_an_asymmetric_frame_balances_moments(write_airframe):
    airframe = _frame(write_airframe)
    hover = hover_solution(airframe)
    assert hover.feasible
    gamma = allocation_matrix(airframe)
    np.testing.assert_allclose(
        gamma @ hover.squared_speeds, [0, 0, airframe.body.weight, 0, 0, 0], atol=1e-9
    )
    # the rotors nearer the centre of gravity carry more (lever rule: 0.3 / 0.1)
    assert hover.squared_speeds[0] == pytest.approx(3.0 * hover.squared_speeds[2])


def test_hover_too_heavy_is_not_feasible(write_airframe):
    airframe = _frame(write_airframe, mass=20.0)
    hover = hover_solution(airframe)
    assert not hover.feasible
    assert "not feasible" in hover.reason
    assert hover.omega == []


def test_rotors_all_ahead_of_the_centre_need_reversible_rotors(write_airframe):
    """All rotors ahead of the CG: only negative thrust on the far pair balances pitch."""
    fixed = _frame(write_airframe, far=0.3)
    assert not hover_solution(fixed).feasible
    reversible = _frame(write_airframe, reversible="true", far=0.3)
    hover = hover_solution(reversible)
    assert hover.feasible
    weight = reversible.body.weight
    # 2 F_near + 2 F_far = W and 0.1 F_near + 0.3 F_far = 0: F_near = 0.75 W, F_far = -0.25 W
    np.testing.assert_allclose(
        np.array(hover.squared_speeds) * 1e-5,
        [0.75 * weight, 0.75 * weight, -0.25 * weight, -0.25 * weight], rtol=1e-9,
    )  # fmt: skip
    assert hover.omega[2] < 0.0


def test_thrust_to_weight_of_a_symmetric_frame_is_full_thrust_over_weight():
    rotor = FX6.rotors[0]
    full = 6 * rotor.k_f * rotor.omega_max**2
    assert thrust_to_weight(FX6) == pytest.approx(full / FX6.body.weight, rel=1e-9)
    # tilted: only the vertical share counts
    tilted = full * math.cos(math.radians(20.0)) / NFX6.body.weight
    assert thrust_to_weight(NFX6) == pytest.approx(tilted, rel=1e-9)


def test_thrust_to_weight_of_an_asymmetric_frame_is_limited_by_balance(write_airframe):
    airframe = _frame(write_airframe)
    full = 4 * 1e-5 * 900.0**2 / airframe.body.weight
    twr = thrust_to_weight(airframe)
    # the near pair saturates first; the far pair runs at a third of it
    assert twr == pytest.approx(full * (1 + 1 / 3) / 2, rel=1e-9)


def test_px4_geometry_has_no_weight():
    airframe = load_airframe(PX4_GEOMETRIES / "quad_x.toml")
    assert thrust_to_weight(airframe) is None
    hover = hover_solution(airframe)
    assert not hover.feasible and "mass unknown" in hover.reason
