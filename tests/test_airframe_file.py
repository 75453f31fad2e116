"""The native airframe format: both rotor forms, coefficients, overrides, defaults."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import AIRFRAMES
from mixer_py import allocation_matrix, load_airframe, rotor_axis, rotor_position

HEAD = (
    "[body]\nmass = 1.0\nIxx = 0.01\nIyy = 0.01\nIzz = 0.02\n"
    "[propulsion]\nk_f = 1e-5\nk_tau = 2e-7\nomega_max = 800.0\n"
)


def test_cartesian_and_paper_forms_are_one_representation(write_airframe):
    chi, arm, gx, gy = 35.0, 0.3, 12.0, -7.0
    c = np.radians([chi, gx, gy])
    position = rotor_position(c[0], arm, 0.05)
    axis = rotor_axis(c[0], c[1], c[2])
    paper = HEAD + (
        f'[[rotors]]\nchi = {chi}\nl = {arm}\ngamma_x = {gx}\ngamma_y = {gy}\nz = 0.05\n'
        'spin = "CW"\n'
    )
    cartesian = HEAD + (
        f"[[rotors]]\nposition = {position.tolist()}\naxis = {(3.0 * axis).tolist()}\n"
        'spin = "CW"\n'
    )
    a = load_airframe(write_airframe(paper, "paper.toml"))
    b = load_airframe(write_airframe(cartesian, "cartesian.toml"))
    np.testing.assert_allclose(a.rotors[0].position, b.rotors[0].position, atol=1e-15)
    np.testing.assert_allclose(b.rotors[0].axis, axis, atol=1e-15)  # normalised
    np.testing.assert_allclose(allocation_matrix(a), allocation_matrix(b), atol=1e-18)


def test_eq22_tilts_about_the_arm_and_its_normal():
    """gamma_x tilts about the arm X_R, gamma_y about Y_R (Figure 7), active rotations."""
    g = math.radians(20.0)
    # an arm along +x: tilting about the arm tips the thrust towards -y (right hand rule)
    np.testing.assert_allclose(rotor_axis(0.0, g, 0.0), [0.0, -math.sin(g), math.cos(g)])
    np.testing.assert_allclose(rotor_axis(0.0, 0.0, g), [math.sin(g), 0.0, math.cos(g)])
    # the same tilt on an arm along +y is the first turned by 90 degrees
    np.testing.assert_allclose(
        rotor_axis(math.pi / 2, g, 0.0), [math.sin(g), 0.0, math.cos(g)], atol=1e-16
    )


def test_thrust_and_torque_coefficients_follow_eqs_18_and_20(write_airframe):
    c_t, c_p, rho, radius = 0.011, 0.0007, 1.1, 0.12
    text = HEAD.replace("k_f = 1e-5\nk_tau = 2e-7\n", "") + (
        f"C_T = {c_t}\nC_P = {c_p}\nair_density = {rho}\nradius = {radius}\n"
        '[[rotors]]\nchi = 0.0\nl = 0.2\nspin = "CCW"\n'
    )
    rotor = load_airframe(write_airframe(text)).rotors[0]
    area = math.pi * radius**2
    assert rotor.k_f == pytest.approx(c_t * rho * area * radius**2, rel=1e-15)
    assert rotor.k_tau == pytest.approx(c_p * rho * area * radius**3, rel=1e-15)


def test_rotor_keys_override_propulsion_defaults(write_airframe):
    text = HEAD + (
        '[[rotors]]\nchi = 0.0\nl = 0.2\nspin = "CW"\n'
        '[[rotors]]\nchi = 180.0\nl = 0.2\nspin = "CCW"\nk_f = 2e-5\nomega_max = 500.0\n'
        "J_TP = 3e-5\n"
    )
    first, second = load_airframe(write_airframe(text)).rotors
    assert (first.k_f, first.omega_max, first.J_TP) == (1e-5, 800.0, 0.0)
    assert (second.k_f, second.omega_max, second.J_TP) == (2e-5, 500.0, 3e-5)
    assert second.k_tau == 2e-7


def test_coaxial_rotors_differ_by_height(write_airframe):
    text = HEAD + (
        '[[rotors]]\nchi = 0.0\nl = 0.2\nz = 0.04\nspin = "CW"\n'
        '[[rotors]]\nchi = 0.0\nl = 0.2\nz = -0.04\nspin = "CCW"\n'
    )
    gamma = allocation_matrix(load_airframe(write_airframe(text)))
    # same lever arm, opposite drag torque
    np.testing.assert_allclose(gamma[:5, 0], gamma[:5, 1], atol=1e-20)
    assert gamma[5, 0] == pytest.approx(-gamma[5, 1])


def test_reversible_rotor_defaults_to_symmetric_speed_range(write_airframe):
    text = HEAD + '[[rotors]]\nchi = 0.0\nl = 0.2\nspin = "CW"\nreversible = true\n'
    rotor = load_airframe(write_airframe(text)).rotors[0]
    assert rotor.reversible
    assert (rotor.omega_min, rotor.omega_max) == (-800.0, 800.0)
    assert rotor.squared_speed_limits == (-640000.0, 640000.0)


def test_products_of_inertia_enter_the_tensor(write_airframe):
    text = HEAD.replace("Izz = 0.02\n", "Izz = 0.02\nIxz = -0.001\n") + (
        '[[rotors]]\nchi = 0.0\nl = 0.2\nspin = "CW"\n'
    )
    inertia = load_airframe(write_airframe(text)).body.inertia
    np.testing.assert_array_equal(
        inertia, [[0.01, 0.0, -0.001], [0.0, 0.01, 0.0], [-0.001, 0.0, 0.02]]
    )


@pytest.mark.parametrize("path", sorted(AIRFRAMES.glob("*.toml")), ids=lambda p: p.stem)
def test_shipped_airframes_state_their_source(path):
    airframe = load_airframe(path)
    assert airframe.name == path.stem
    assert airframe.source and airframe.description
    assert airframe.body is not None
