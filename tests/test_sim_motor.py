"""Motors (sim/motor.py): thrust model, speed limits and first-order lag."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from conftest import AIRFRAMES
from mixer_py import load_airframe
from mixer_py.sim import (
    MotorModel,
    VehicleModel,
    command_from_thrust,
    initial_state,
    rk4_step,
    step_commands,
    thrust_from_command,
)

FACTORS = [0.0, 0.3, 0.7, 1.0]


def fx6(**changes):
    airframe = load_airframe(AIRFRAMES / "fx6.toml")
    if changes:
        airframe = replace(airframe, rotors=tuple(replace(r, **changes) for r in airframe.rotors))
    return airframe


def test_step_response_reaches_63_percent_at_one_time_constant():
    airframe = fx6()
    model, motors = VehicleModel.from_airframe(airframe), MotorModel.from_airframe(airframe)
    tau = airframe.rotors[0].motor_time_constant
    assert tau == 0.0125
    target = np.full(6, 600.0)
    state = initial_state(model)  # rotors stopped
    samples = [state.rotor_speed]
    dt = tau / 50
    for _ in range(150):
        state = rk4_step(model, motors, state, target, dt)
        samples.append(state.rotor_speed)
    speeds = np.array(samples)[:, 0]
    assert speeds[50] == pytest.approx((1.0 - math.exp(-1.0)) * 600.0, rel=1e-12)
    assert speeds[50] / 600.0 == pytest.approx(0.632, abs=5e-4)
    # the response obeys omega_dot = (omega_cmd - omega) / tau (central differences)
    derivative = (speeds[2:] - speeds[:-2]) / (2 * dt)
    np.testing.assert_allclose(derivative, (600.0 - speeds[1:-1]) / tau, rtol=2e-3)
    assert np.all(np.diff(speeds) > 0.0) and speeds.max() < 600.0


def test_zero_time_constant_follows_the_command_at_once():
    airframe = fx6(motor_time_constant=0.0)
    model, motors = VehicleModel.from_airframe(airframe), MotorModel.from_airframe(airframe)
    state = rk4_step(model, motors, initial_state(model), np.full(6, 500.0), 1e-3)
    np.testing.assert_array_equal(state.rotor_speed, 500.0)


def test_speed_limits_are_respected():
    airframe = fx6(omega_min=100.0)
    model, motors = VehicleModel.from_airframe(airframe), MotorModel.from_airframe(airframe)
    speed = motors.speed_from_command(np.array([-1, 0, 0.5, 1, 2, np.inf]))
    np.testing.assert_array_equal(speed, [100.0, 100.0, 838.0 * math.sqrt(0.5), 838, 838, 838])
    rng = np.random.default_rng(3)
    state = initial_state(model, rotor_speed=np.full(6, 300.0))
    for _ in range(300):
        state = step_commands(model, motors, state, rng.uniform(-0.5, 1.5, 6), 2e-3)
        assert np.all(state.rotor_speed >= 100.0) and np.all(state.rotor_speed <= 838.0)
    far = rk4_step(model, motors, state, np.full(6, 5000.0), 1.0)
    np.testing.assert_allclose(far.rotor_speed, 838.0, rtol=1e-12)
    assert np.all(far.rotor_speed <= 838.0)


def test_reversible_commands_run_backwards_down_to_minus_omega_max():
    airframe = fx6(reversible=True, omega_min=-838.0)
    motors = MotorModel.from_airframe(airframe, thrust_model_factor=0.4)
    speed = motors.speed_from_command(np.array([-1.0, -0.5, 0.0, 0.5, 1.0, -2.0]))
    np.testing.assert_allclose(speed[[0, 4, 5]], [-838.0, 838.0, -838.0])
    assert speed[1] == pytest.approx(-speed[3], rel=1e-15) and speed[1] < 0.0
    assert speed[2] == 0.0


@pytest.mark.parametrize("f", FACTORS)
def test_thrust_model_round_trip(f):
    y = np.linspace(-1.0, 1.0, 401)
    t = thrust_from_command(y, f)
    np.testing.assert_allclose(t, np.sign(y) * (f * y**2 + (1 - f) * np.abs(y)), atol=1e-15)
    np.testing.assert_allclose(command_from_thrust(t, f), y, atol=1e-12)
    airframe = fx6(reversible=True, omega_min=-838.0)
    motors = MotorModel.from_airframe(airframe, thrust_model_factor=f)
    commands = np.resize(y, (67, 6))
    for command in commands:
        speed = motors.speed_from_command(command)
        # normalized thrust is (omega / omega_max)^2, signed: the thrust the command asks for
        np.testing.assert_allclose(np.sign(speed) * (speed / 838.0) ** 2,
                                   thrust_from_command(command, f), atol=1e-14)  # fmt: skip
        np.testing.assert_allclose(motors.command_from_speed(speed), command, atol=1e-12)


def test_thrust_model_factor_is_validated():
    with pytest.raises(ValueError, match="thrust_model_factor"):
        MotorModel.from_airframe(fx6(), thrust_model_factor=1.5)
