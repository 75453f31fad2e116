"""Coaxial pairs (airframe/coaxial.py): found by geometry, the lower rotor's thrust and
power factors, and the hover power they cost against a flat octorotor."""

from __future__ import annotations

import tomllib

import pytest

from conftest import AIRFRAMES
from mixer_py import load_airframe
from mixer_py.sim import hover_power

PAIR = """
[body]
mass = 1.0
Ixx = 0.01
Iyy = 0.01
Izz = 0.02
[propulsion]
k_f = 8e-6
k_tau = 1e-7
omega_max = 900.0
coaxial_thrust_factor = 0.75
coaxial_power_factor = 1.1
[[rotors]]
position = [0.2, 0.0, 0.05]
axis = [0.0, 0.3, 1.0]
spin = "CW"
[[rotors]]
position = [{x}, {y}, {z}]
axis = [0.0, 0.3, 1.0]
spin = "CCW"
[[rotors]]
position = [-0.2, 0.0, 0.0]
spin = "CW"
[[rotors]]
position = [0.0, 0.2, 0.0]
spin = "CCW"
"""


def test_pairs_are_found_on_a_tilted_axis_line(write_airframe):
    # rotor 2 is 0.1 m behind rotor 1 along their common (tilted) axis: in its wake
    n = [0.0, 0.3 / 1.0440306508910551, 1.0 / 1.0440306508910551]
    below = [0.2, -0.1 * n[1], 0.05 - 0.1 * n[2]]
    airframe = load_airframe(write_airframe(PAIR.format(x=below[0], y=below[1], z=below[2])))
    assert [r.coaxial_lower for r in airframe.rotors] == [False, True, False, False]
    assert airframe.rotors[1].k_f == pytest.approx(0.75 * 8e-6, rel=1e-15)
    assert airframe.rotors[1].k_tau == pytest.approx(1.1 * 1e-7, rel=1e-15)
    assert airframe.rotors[0].k_f == 8e-6 and airframe.rotors[0].k_tau == 1e-7
    # 1 cm off the line: not coaxial, no factor
    off = load_airframe(write_airframe(PAIR.format(x=0.21, y=below[1], z=below[2])))
    assert not any(r.coaxial_lower for r in off.rotors) and off.rotors[1].k_f == 8e-6


def test_coax_x8_needs_more_hover_power_than_octa_x_by_the_documented_factor():
    coax, octa = (load_airframe(AIRFRAMES / f"{n}.toml") for n in ("coax_x8", "octa_x"))
    doc = tomllib.loads((AIRFRAMES / "coax_x8.toml").read_text())["propulsion"]
    c_t, c_p = doc["coaxial_thrust_factor"], doc["coaxial_power_factor"]
    assert (c_t, c_p) == (0.8, 1.0)
    assert coax.body.mass == octa.body.mass and coax.rotors[0].k_f == octa.rotors[0].k_f
    assert coax.rotors[0].k_tau == octa.rotors[0].k_tau
    assert [r.coaxial_lower for r in coax.rotors] == [False, True] * 4
    # the allocation's hover split (minimum-norm squared speeds): lower at c_t x the upper's
    # squared speed, u (1 + c_t^2) k_f = 2 T per pair; power k_tau u^1.5 (1 + c_p c_t^1.5)
    factor = (1.0 + c_p * c_t**1.5) / 2.0 * (2.0 / (1.0 + c_t**2)) ** 1.5
    ratio = hover_power(coax).shaft_power / hover_power(octa).shaft_power
    assert ratio == pytest.approx(factor, rel=1e-9)
    assert ratio == pytest.approx(1.155, abs=5e-4)  # the figure in docs and coax_x8.toml
