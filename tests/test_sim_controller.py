"""The cascaded controller (sim/controller.py): commands in mixer units with the right signs."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from conftest import AIRFRAMES
from mixer_py import hover_solution, load_airframe, mixer_tables
from mixer_py.sim import VehicleModel, initial_state
from mixer_py.sim.controller import Controller, Setpoint, control


def named(tables, command):
    return dict(zip(tables.axes, command, strict=True))


def setup(name):
    airframe = load_airframe(AIRFRAMES / f"{name}.toml")
    tables = mixer_tables(airframe)
    model = VehicleModel.from_airframe(airframe)
    return airframe, tables, Controller.from_airframe(airframe, tables), initial_state(model)


@pytest.mark.parametrize("name", ["fx6", "nfx6", "quad_x", "octa_x"])
def test_at_the_setpoint_it_commands_the_hover_thrust(name):
    airframe, tables, controller, state = setup(name)
    command = control(controller, state, Setpoint())
    thrust = tables.axes.index("thrust")
    np.testing.assert_allclose(np.delete(command, thrust), 0.0, atol=1e-12)
    # the tables turn it into the hover solution's motor thrusts (omega / omega_max)^2
    np.testing.assert_allclose(
        tables.mix @ command, np.array(hover_solution(airframe).throttle) ** 2, rtol=1e-9
    )


def test_flat_frame_tilts_nose_down_to_go_forward_and_yaws_left():
    _, tables, controller, state = setup("fx6")
    command = named(tables, control(controller, state, Setpoint(np.array([1.0, 0, 0]))))
    assert command["pitch"] > 0.0 and abs(command["roll"]) < 1e-12  # +pitch (FLU) tilts to +x
    command = named(tables, control(controller, state, Setpoint(np.array([0, 1.0, 0]))))
    assert command["roll"] < 0.0  # to go left (+y) roll left, a negative roll in FLU
    command = named(tables, control(controller, state, Setpoint(yaw=0.3)))
    assert command["yaw"] > 0.0
    spinning = replace(state, angular_velocity=np.array([1.0, 0.0, 0.0]))
    assert control(controller, spinning, Setpoint())[tables.axes.index("roll")] < 0.0


def test_fully_actuated_frame_pushes_sideways_without_tilting():
    _, tables, controller, state = setup("nfx6")
    assert controller.fully_actuated
    command = named(tables, control(controller, state, Setpoint(np.array([1.0, -1, 0]))))
    assert command["fx"] > 0.0 and command["fy"] < 0.0
    assert abs(command["roll"]) < 1e-12 and abs(command["pitch"]) < 1e-12
