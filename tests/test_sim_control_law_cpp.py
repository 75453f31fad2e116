"""The C++ controller cycle (mixer_sim/control_law.hpp, _core.ControlLaw) against its oracle
sim.control_law.control_step: bit for bit over runs of cycles with random states, targets
and saturation flags, on a flat and a fully actuated frame, including upside down; and the
closed loop flies the same trajectory, to the last bit, with either."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from mixer_py import load_airframe, mixer_tables
from mixer_py.sim import loop
from mixer_py.sim.control_law import control_step
from mixer_py.sim.controller import Controller, ControllerMemory, Target, windup_flags
from mixer_py.sim.loop import control_law, run_closed_loop, set_target
from mixer_py.sim.scenarios import AIRFRAME_DIR, scenario


def random_state(rng: np.random.Generator, rotors: int, upside_down: bool) -> np.ndarray:
    q = rng.standard_normal(4)
    if upside_down:  # body z pointing down: the law's roll-over branch
        q = np.array([0.0, 1.0, 0.0, 0.0]) + 1e-9 * rng.standard_normal(4)
    q /= np.linalg.norm(q)
    position = rng.normal(0.0, 3.0, 3) + np.array([0.0, 0.0, 10.0])
    parts = [position, rng.normal(0.0, 2.0, 3), q, rng.normal(0.0, 2.0, 3)]
    return np.concatenate([*parts, rng.uniform(100, 900, rotors)])


def random_target(rng: np.random.Generator, attitude: bool) -> Target:
    yaw = rng.uniform(-math.pi, math.pi)
    fixed = None
    if attitude:
        q = rng.standard_normal(4)
        w, x, y, z = (q / np.linalg.norm(q)).tolist()
        fixed = (w, x, y, z)
    px, py, pz, vx, vy, vz = rng.normal(0.0, 4.0, 6).tolist()
    return Target(px, py, pz, vx, vy, vz, math.cos(yaw / 2), math.sin(yaw / 2), fixed)


@pytest.mark.parametrize("name", ["fx6", "nfx6"])
def test_the_cpp_law_equals_the_python_law_bit_for_bit(name):
    airframe = load_airframe(AIRFRAME_DIR / f"{name}.toml")
    tables = mixer_tables(airframe)
    controller = Controller.from_airframe(airframe, tables)
    assert controller.fully_actuated == (name == "nfx6")
    rng = np.random.default_rng(12)
    m, n = len(tables.axes), airframe.rotor_count
    for run in range(40):
        law, memory = control_law(controller), ControllerMemory()
        target = random_target(rng, attitude=run % 3 == 1)
        set_target(law, target)
        flags: list[int] = [0] * m
        command, desired = np.zeros(m), np.zeros(4)
        for cycle in range(25):
            x = random_state(rng, n, upside_down=run % 5 == 4)
            dt = 0.0 if cycle == 0 else 1e-3
            expected = control_step(controller, memory, x.tolist(), target, flags, dt)
            law.step(x, dt, command, desired)
            assert command.tolist() == expected
            assert desired.tolist() == list(memory.desired)
            assert law.velocity_integral == memory.velocity_integral
            assert law.rate_integral == memory.rate_integral
            saturation = rng.integers(-1, 2, m).astype(np.int8)
            limit = (rng.integers(-1, 2, n) * (rng.random() < 0.7)).astype(np.int8)
            flags = list(windup_flags(saturation.tolist(), limit.tolist()))
            law.set_saturation(saturation, limit)


def test_the_cpp_law_refuses_wrong_buffers():
    airframe = load_airframe(AIRFRAME_DIR / "fx6.toml")
    law = control_law(Controller.from_airframe(airframe, mixer_tables(airframe)))
    state = random_state(np.random.default_rng(1), 6, False)
    with pytest.raises(ValueError, match="writeable contiguous float64"):
        law.step(state, 1e-3, np.zeros(4, np.float32), np.zeros(4))
    with pytest.raises(ValueError, match="writeable contiguous float64"):
        law.step(state, 1e-3, np.zeros(5), np.zeros(4))
    with pytest.raises(ValueError, match="13 \\+ N"):
        law.step(state[:12], 1e-3, np.zeros(4), np.zeros(4))


class PythonLaw:
    """_core.ControlLaw's interface around the oracle, for the loop."""

    def __init__(self, controller: Controller) -> None:
        self.controller, self.memory = controller, ControllerMemory()
        self.flags: list[int] = [0] * len(controller.tables.axes)
        self.target: Target | None = None

    def set_target(self, target: list[float], q_fixed: list[float] | None) -> None:
        q = None if q_fixed is None else (q_fixed[0], q_fixed[1], q_fixed[2], q_fixed[3])
        self.target = Target(*target, q)

    def step(self, state, dt, command, desired) -> None:
        assert self.target is not None
        command[:] = control_step(self.controller, self.memory, state.tolist(), self.target,
                                  self.flags, dt)  # fmt: skip
        desired[:] = self.memory.desired

    def set_saturation(self, saturation, motor_limit) -> None:
        self.flags = list(windup_flags(saturation.tolist(), motor_limit.tolist()))


@pytest.mark.parametrize(
    ("name", "airframe"), [("yaw_saturation", "fx6"), ("sideways", "nfx6"), ("motor_stop", "fx6")]
)
def test_the_closed_loop_flies_alike_with_either_law(monkeypatch, name, airframe):
    chosen = replace(scenario(name, AIRFRAME_DIR / f"{airframe}.toml", rate=500.0),
                     duration=1.5)  # fmt: skip
    with_cpp = run_closed_loop(chosen)
    monkeypatch.setattr(loop, "control_law", PythonLaw)
    with_python = run_closed_loop(chosen)
    for key in ("position", "quaternion", "rotor_speed", "desired_attitude", "outputs"):
        assert np.array_equal(getattr(with_cpp, key), getattr(with_python, key)), key
