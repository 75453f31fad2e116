"""Energy (sim/energy.py): hover power against momentum theory, tilt cost, endurance."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

from conftest import AIRFRAMES
from mixer_py import load_airframe
from mixer_py.sim import DEFAULT_EFFICIENCY, Battery, hover_power, run_energy

RADIUS = 0.1  # m, propeller radius of RotorS firefly.xacro (an explicit override here)
RHO = 1.225  # kg/m^3


def test_hover_power_of_fx6_against_momentum_theory():
    airframe = load_airframe(AIRFRAMES / "fx6.toml")
    rotor, body = airframe.rotors[0], airframe.body
    power = hover_power(airframe, radius=RADIUS)
    # independent of the allocation code: six equal level rotors share the weight
    thrust = body.mass * body.gravity / 6
    shaft = 6 * rotor.k_tau * (thrust / rotor.k_f) ** 1.5  # k_tau omega^3, omega^2 = T / k_f
    ideal = 6 * thrust**1.5 / math.sqrt(2 * RHO * math.pi * RADIUS**2)
    assert power.shaft_power == pytest.approx(shaft, rel=1e-12)
    assert power.ideal_power == pytest.approx(ideal, rel=1e-12)
    assert power.figure_of_merit == pytest.approx(ideal / shaft, rel=1e-12)
    assert 0.4 < power.figure_of_merit < 0.85
    assert power.electrical_power == pytest.approx(shaft / DEFAULT_EFFICIENCY, rel=1e-15)


def test_nfx6_pays_the_tilt_in_hover_power():
    fx6 = hover_power(load_airframe(AIRFRAMES / "fx6.toml"), radius=RADIUS)
    nfx6 = hover_power(load_airframe(AIRFRAMES / "nfx6.toml"), radius=RADIUS)
    gamma = math.radians(20.0)  # nfx6.toml: gamma_x = -P_i * 20 deg
    ratio = nfx6.shaft_power / fx6.shaft_power
    assert ratio == pytest.approx((1 / math.cos(gamma)) ** 1.5, rel=1e-9)
    assert nfx6.figure_of_merit == pytest.approx(fx6.figure_of_merit, rel=1e-12)


def test_endurance_from_the_battery():
    battery = Battery(5000.0, 14.8, 0.8)
    assert battery.usable_energy == pytest.approx(5.0 * 3600 * 14.8 * 0.8, rel=1e-15)
    power = hover_power(load_airframe(AIRFRAMES / "fx6.toml"), battery=battery, efficiency=0.7)
    assert power.electrical_power == pytest.approx(power.shaft_power / 0.7, rel=1e-15)
    assert power.endurance == pytest.approx(battery.usable_energy / power.electrical_power)
    assert 10 * 60 < power.endurance < 40 * 60  # a plausible Firefly-class hover time
    with pytest.raises(ValueError, match="battery"):
        Battery(5000.0, -1.0)
    with pytest.raises(ValueError, match="efficiency"):
        hover_power(load_airframe(AIRFRAMES / "fx6.toml"), efficiency=1.5)


def test_energy_over_a_run_integrates_the_power():
    k_tau = np.array([1e-7, 2e-7])
    times = np.linspace(0.0, 2.0, 201)
    speed = np.column_stack([np.full(201, 500.0), 300.0 + 100.0 * times])  # second ramps
    energy = run_energy(times, speed, k_tau, efficiency=0.5)
    # exact: int 1e-7 500^3 dt + int 2e-7 (300 + 100 t)^3 dt, over 0.5
    exact = 1e-7 * 500.0**3 * 2.0 + 2e-7 * (500.0**4 - 300.0**4) / 400.0
    assert energy == pytest.approx(exact / 0.5, rel=1e-4)


def test_hover_command_follows_the_thrust_model():
    airframe = load_airframe(AIRFRAMES / "quad_x.toml")
    linear = hover_power(airframe)
    squared = hover_power(airframe, thrust_model_factor=1.0)
    t = np.array(linear.throttle) ** 2
    np.testing.assert_allclose(linear.command, t, rtol=1e-12)  # f = 0: y = t
    np.testing.assert_allclose(squared.command, linear.throttle, rtol=1e-12)  # f = 1: y^2 = t


def test_figure_of_merit_with_the_airframes_own_radius(write_airframe):
    text = (AIRFRAMES / "fx6.toml").read_text()
    radius = tomllib.loads(text)["propulsion"]["radius"]  # the file's, read independently
    assert text.count("radius = 0.1\n") == 1
    for r in (radius, 0.12):
        airframe = load_airframe(write_airframe(text.replace("radius = 0.1\n", f"radius = {r}\n")))
        rotor, body = airframe.rotors[0], airframe.body
        power = hover_power(airframe)  # no radius given: each rotor's own
        thrust = body.mass * body.gravity / 6
        ideal = 6 * thrust**1.5 / math.sqrt(2 * RHO * math.pi * r**2)
        shaft = 6 * rotor.k_tau * (thrust / rotor.k_f) ** 1.5
        assert power.radius == [r] * 6
        assert power.ideal_power == pytest.approx(ideal, rel=1e-12)
        assert power.figure_of_merit == pytest.approx(ideal / shaft, rel=1e-12)
    assert hover_power(load_airframe(AIRFRAMES / "hex_x.toml")).figure_of_merit is None


def test_coefficients_set_k_f_k_tau_and_the_merit_of_momentum_theory(write_airframe):
    c_t, c_p, r = 0.0105, 0.0008, 0.12  # T = C_T rho A (omega r)^2, P = C_P rho A (omega r)^3
    text = (AIRFRAMES / "quad_x.toml").read_text()
    text = text.replace("k_f = 8.54858e-6\nk_tau = 1.36777e-7\n",
                        f"C_T = {c_t}\nC_P = {c_p}\n").replace("radius = 0.1\n", f"radius = {r}\n")
    airframe = load_airframe(write_airframe(text))
    area = math.pi * r**2
    assert airframe.rotors[0].k_f == pytest.approx(c_t * RHO * area * r**2, rel=1e-15)
    assert airframe.rotors[0].k_tau == pytest.approx(c_p * RHO * area * r**3, rel=1e-15)
    # momentum theory: FM = C_T^1.5 / (sqrt(2) C_P), whatever the thrust
    merit = hover_power(airframe).figure_of_merit
    assert merit == pytest.approx(c_t**1.5 / (math.sqrt(2.0) * c_p), rel=1e-12)


def test_efficiency_keys_replace_the_planning_figure():
    quad = load_airframe(AIRFRAMES / "quad_x.toml")  # motor 0.80, ESC 0.95
    doc = tomllib.loads((AIRFRAMES / "quad_x.toml").read_text())["propulsion"]
    eta = doc["motor_efficiency"] * doc["esc_efficiency"]
    power = hover_power(quad)
    assert power.efficiency == pytest.approx(eta, rel=1e-15)
    assert power.electrical_power == pytest.approx(power.shaft_power / eta, rel=1e-12)
    assert hover_power(quad, efficiency=0.5).electrical_power == pytest.approx(
        power.shaft_power / 0.5, rel=1e-12)  # fmt: skip
    assert hover_power(load_airframe(AIRFRAMES / "hex_x.toml")).efficiency == DEFAULT_EFFICIENCY
