"""The battery (airframe [battery], sim/battery.py): voltage sag and the reachable rotor
speed, the discharge at hover against closed forms, and the pack in a closed-loop run."""

from __future__ import annotations

import math
import tomllib
from dataclasses import replace

import numpy as np
import pytest

from conftest import AIRFRAMES
from mixer_py import _core, load_airframe
from mixer_py.airframe.model import BatteryPack
from mixer_py.sim import (
    CppPlant,
    MotorModel,
    VehicleModel,
    hover_power,
    initial_state,
    run_closed_loop,
    scenario,
    step_commands,
)
from mixer_py.sim.battery import BatteryState, discharge, load_current, open_circuit_voltage
from mixer_py.sim.metrics import metrics

LIPO = (3.27, 3.61, 3.69, 3.71, 3.73, 3.75, 3.79, 3.83, 3.87, 3.92, 4.20)  # docs' table


def pack(cells=4, mah=5000.0, resistance=0.005, usable=0.8, curve=LIPO):
    return BatteryPack(cells, mah, resistance, usable, tuple(curve))


def test_open_circuit_voltage_interpolates_the_cell_curve():
    p = pack()
    assert open_circuit_voltage(p, 1.0) == pytest.approx(4 * 4.20, rel=1e-15)
    assert open_circuit_voltage(p, 0.0) == pytest.approx(4 * 3.27, rel=1e-15)
    assert open_circuit_voltage(p, 0.55) == pytest.approx(4 * (3.75 + 3.79) / 2, rel=1e-12)
    assert open_circuit_voltage(p, 0.93) == pytest.approx(4 * (3.92 + 0.3 * 0.28), rel=1e-12)


def test_omega_max_falls_with_the_charge_by_the_sag_model():
    p, power, r = pack(), 300.0, 4 * 0.005  # W, ohm

    def terminal(charge):
        ocv = open_circuit_voltage(p, charge)
        current = (ocv - math.sqrt(ocv**2 - 4 * r * power)) / (2 * r)  # P = (OCV - I R) I
        assert (ocv - current * r) * current == pytest.approx(power, rel=1e-12)
        return ocv - current * r

    reference = terminal(1.0)  # the full pack at this load: omega_max as given
    assert reference < 4 * 4.20
    state, scales = BatteryState(p), []
    for charge in (1.0, 0.7, 0.45, 0.2):
        state.charge = charge
        scales.append(state.drain(power, 0.0))  # no time: the state of charge stays
        assert state.voltage == pytest.approx(terminal(charge), rel=1e-12)
        assert scales[-1] == pytest.approx(terminal(charge) / reference, rel=1e-12)
    assert scales[0] == 1.0 and scales == sorted(scales, reverse=True) and scales[-1] < 0.9
    assert state.drain(0.5 * power, 0.0) < 1.0  # at 0.2 still below V_ref at a lighter load
    state.charge = 1.0
    assert state.drain(0.5 * power, 0.0) == 1.0  # capped: a lighter load does not raise it
    assert load_current(p, 0.5, 1e6) is None  # beyond the pack: no real current


def test_endurance_of_a_constant_current_ideal_pack_is_capacity_over_current():
    # flat curve and no resistance: at constant power the current is P / V, constant
    flat = pack(cells=3, mah=2200.0, resistance=0.0, usable=0.75, curve=(3.7, 3.7))
    power = 80.0
    current = power / (3 * 3.7)
    run = discharge(flat, power)
    assert run.endurance == pytest.approx(0.75 * 2.2 * 3600 / current, rel=1e-12)
    assert not run.limited and run.end_charge == pytest.approx(0.25, abs=1e-12)
    # with resistance the current is still constant on a flat curve: the root of the quadratic
    lossy = replace(flat, internal_resistance=0.01)
    r = 3 * 0.01
    current = (3 * 3.7 - math.sqrt((3 * 3.7) ** 2 - 4 * r * power)) / (2 * r)
    assert discharge(lossy, power).endurance == pytest.approx(0.75 * 2.2 * 3600 / current,
                                                             rel=1e-12)  # fmt: skip


def test_energy_of_fx6_drains_its_own_pack():
    airframe = load_airframe(AIRFRAMES / "fx6.toml")
    doc = tomllib.loads((AIRFRAMES / "fx6.toml").read_text())["battery"]
    power = hover_power(airframe)
    assert airframe.battery is not None and airframe.battery.cells == doc["cells"] == 4
    full, half, empty = power.drain
    assert (full.label, half.label, empty.label) == ("full", "half", "empty")
    assert [d.battery.charge for d in power.drain] == pytest.approx([1.0, 0.6, 0.2])
    top = max(power.throttle)
    for point in power.drain:
        assert point.throttle == pytest.approx(top / point.battery.speed_scale, rel=1e-12)
        assert point.battery.voltage * point.battery.current == pytest.approx(
            power.electrical_power, rel=1e-12)  # fmt: skip
    assert full.throttle == pytest.approx(top, rel=1e-12)  # omega_max: full pack, hover load
    assert full.throttle < half.throttle < empty.throttle < 1.0
    # the integral lies between the bounds of its lowest and highest current
    q = doc["capacity_mAh"] * 3.6 * 0.8
    currents = [d.battery.current for d in power.drain]
    assert q / max(currents) < power.endurance < q / min(currents)
    assert not power.endurance_limited


def test_sag_cuts_the_hover_short():
    airframe = load_airframe(AIRFRAMES / "fx6.toml")
    weak = replace(airframe, battery=replace(airframe.battery, internal_resistance=0.15))
    normal, short = hover_power(airframe), hover_power(weak)
    assert short.endurance_limited and short.endurance < 0.8 * normal.endurance
    assert short.drain[-1].throttle is None or short.drain[-1].throttle > 1.0


def test_cpp_plant_speed_scale_matches_the_python_model():
    airframe = load_airframe(AIRFRAMES / "fx6.toml")
    model = VehicleModel.from_airframe(airframe)
    motors = replace(MotorModel.from_airframe(airframe), speed_scale=0.87)
    state = initial_state(model, rotor_speed=np.full(6, 500.0))
    plant = CppPlant(model, MotorModel.from_airframe(airframe))
    plant.set_state(state)
    plant.core.set_speed_scale(0.87)
    command = np.array([1.0, 0.9, 0.7, 0.6, 0.8, 1.0])
    for _ in range(200):
        state = step_commands(model, motors, state, command, 1e-3)
    plant.step_commands(command, 1e-3, 200)
    cpp = plant.state()
    assert float(state.rotor_speed[0]) == pytest.approx(0.87 * 838.0, rel=1e-4)  # y = 1
    for name in ("position", "velocity", "attitude", "angular_velocity", "rotor_speed"):
        a, b = getattr(state, name), getattr(cpp, name)
        assert np.max(np.abs(a - b)) <= 1e-9 * max(1.0, float(np.max(np.abs(a)))), name
    with pytest.raises(ValueError, match="speed_scale"):
        plant.core.set_speed_scale(1.5)
    assert isinstance(plant.core, _core.Plant)


def test_closed_loop_reports_the_pack():
    result = run_closed_loop(scenario("hover"))  # fx6, 8 s, with its 4S 5000 mAh pack
    m = metrics(result)
    p = result.airframe.battery
    assert result.battery is not None and result.battery.shape == (len(result.times), 3)
    # the charge drawn: the electrical energy over the mean terminal voltage, in mAh
    drawn = (1.0 - m.battery_charge_final) * p.capacity_mah * 3.6  # A s
    assert drawn == pytest.approx(m.energy / float(np.mean(result.battery[:, 1])), rel=2e-3)
    assert m.battery_voltage_min <= m.battery_voltage_final < p.full_voltage
    assert m.omega_max_final == pytest.approx(result.battery[-1, 2] * 838.0, rel=1e-12)
    reference = result.battery[0, 1]  # V_ref: the full pack at the starting hover
    assert m.omega_max_final == pytest.approx(838.0 * m.battery_voltage_final / reference,
                                              rel=1e-12)  # fmt: skip
    assert m.omega_max_final < 838.0
    assert m.altitude_held and m.attitude_held
    bare = metrics(run_closed_loop(scenario("hover", str(AIRFRAMES / "octa_x.toml"))))
    assert bare.battery_charge_final is None and bare.omega_max_final is None
