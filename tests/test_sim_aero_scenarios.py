"""Closed loops with the aerodynamics and the wind: a hexarotor's yaw spin after a rotor
stop bounded by the rotor drag, the lean into a steady wind (against a trim worked out on the
Python model), the turbulence scenario, and the command line's --wind and --turbulence."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import fsolve

from conftest import AIRFRAMES
from mixer_py import load_airframe
from mixer_py.cli import main
from mixer_py.sim import Disturbance, VehicleModel, initial_state, rigid_body_derivative
from mixer_py.sim.loop import ExitStatus, run_closed_loop
from mixer_py.sim.metrics import metrics
from mixer_py.sim.scenarios import SCENARIOS, SetpointChange, scenario
from mixer_py.sim.wind import TURBULENCE_LEVELS, Turbulence, Wind

AERO_KEYS = ("c_Dx", "c_Dy", "c_Dz", "k_d", "k_z", "k_h", "k_flap")
BATTERY_LINES = ("[battery]", "cells", "capacity_mAh", "internal_resistance")
FX6 = AIRFRAMES / "fx6.toml"


def without(source, tmp_path, prefixes):
    """A copy of an airframe file without the lines that start with `prefixes`."""
    lines = source.read_text().splitlines(keepends=True)
    path = tmp_path / f"{source.stem}_without_{len(prefixes)}.toml"
    path.write_text("".join(line for line in lines if not line.startswith(prefixes)))
    return path


def without_air(tmp_path):
    """fx6.toml without its aerodynamic keys (and pack): the same vehicle in a vacuum."""
    path = without(FX6, tmp_path, AERO_KEYS + BATTERY_LINES)
    assert VehicleModel.from_airframe(load_airframe(path)).aerodynamics is None
    return path


def without_pack(source, tmp_path):
    """The airframe at a constant voltage: its [battery] removed. The tests of the
    aerodynamics below isolate them from the pack's sag, which slowly lowers omega_max
    (a draining pack keeps the sink rate growing; test_sim_battery.py)."""
    path = without(source, tmp_path, BATTERY_LINES)
    assert load_airframe(path).battery is None
    return path


def high_motor_stop(path):
    """fx6's motor_stop (px4; rotor 0, CW, stops at 1 s) from 80 m, for 20 s."""
    return run_closed_loop(replace(scenario("motor_stop", path, "px4"), duration=20.0,
                                   setpoints=(SetpointChange(0.0, (0.0, 0.0, 80.0)),)))  # fmt: skip


def test_the_yaw_spin_after_a_hexarotor_rotor_stop_is_bounded_by_aerodynamic_damping(tmp_path):
    """With rotor 0 stopped no positive yaw moment is left (test_sim_scenarios.py), so the
    drag torques of the running rotors, tau_d = sum P_i k_tau w_i^2, spin the vehicle up.
    In a vacuum nothing stops it: r grows by tau_d / Izz every second until the crash. With
    air, a hub at l moving at r l in the rotor plane feels the H-force -k_d |w_i| r l, so the
    yaw damping is D = k_d l^2 sum |w_i| and r settles at tau_d / D (and the sink rate at
    the speed where the induced inflow makes up the lost thrust)."""
    air = high_motor_stop(without_pack(FX6, tmp_path))
    vacuum = high_motor_stop(without_air(tmp_path))
    airframe = air.airframe
    spin, k_tau = (np.array([getattr(r, k) for r in airframe.rotors]) for k in ("spin", "k_tau"))
    izz, k_d, arm = airframe.body.inertia[2, 2], airframe.rotors[0].k_d, 0.215

    def drag_torque(result, k):
        w = result.rotor_speed[k]
        return float(np.sum(spin * k_tau * w * np.abs(w)))

    r_air, r_vacuum = air.angular_velocity[:, 2], vacuum.angular_velocity[:, 2]
    # in a vacuum: still spinning up at tau_d / Izz when it hits the ground
    assert vacuum.status is ExitStatus.CRASHED
    end = len(r_vacuum) - 1
    late = (r_vacuum[end] - r_vacuum[end - 1000]) / 1.0
    assert late == pytest.approx(drag_torque(vacuum, end) / izz, rel=0.1) and late < -0.05
    # in air: it flies on, the yaw rate settles at tau_d / D and the sink rate levels off
    assert air.status is ExitStatus.COMPLETED
    assert abs(r_air[-1] - r_air[-6000]) < 0.05
    damping = k_d * arm**2 * np.sum(np.abs(air.rotor_speed[-1]))
    # measured -0.41 against -0.45 rad/s: the rest is the H-force of unequal rotors in the
    # sinking, slightly tilted flight (the airspeed has an in-plane part of its own)
    assert r_air[-1] == pytest.approx(drag_torque(air, -1) / damping, rel=0.15)
    assert abs(air.velocity[-1, 2] - air.velocity[-6000, 2]) < 0.05
    assert 2.0 * np.abs(r_air).max() < np.abs(r_vacuum).max()  # 0.41 against 1.03 rad/s


def trim_in_wind(airframe, wind):
    """Level-yaw pitch (rad) and common rotor speed (rad/s) at which the Python model's
    acceleration is zero, hovering in the steady wind (the earth-frame force balance)."""
    model = VehicleModel.from_airframe(airframe)
    n = airframe.rotor_count

    def residual(x):
        state = initial_state(model, euler=[0.0, x[0], 0.0], rotor_speed=np.full(n, x[1]))
        rate = rigid_body_derivative(model, state, Disturbance(wind_world=np.array(wind)))
        return [rate.velocity[0], rate.velocity[2]]

    pitch, speed = fsolve(residual, [0.0, 500.0])
    return pitch, speed


def test_a_hover_in_a_steady_wind_leans_into_it_by_the_trim_angle():
    """A 5 m/s wind along +x blows the vehicle downwind (rotor drag and parasitic drag), so
    it holds position nose up (negative pitch in FLU) by the angle at which thrust, drag and
    weight balance: found on the model by a root finder, flown by the closed loop."""
    chosen = replace(SCENARIOS["hover"], disturbances=(), duration=6.0, hold_from=4.0,
                     wind=Wind((5.0, 0.0, 0.0)))  # fmt: skip
    result = run_closed_loop(chosen)
    pitch, speed = trim_in_wind(result.airframe, (5.0, 0.0, 0.0))
    assert math.degrees(pitch) == pytest.approx(-12.1, abs=0.2)  # about atan(3.2 N / m g)
    euler = np.degrees(result.euler[4000:])
    assert euler[:, 1].mean() == pytest.approx(math.degrees(pitch), abs=0.1)
    assert np.abs(euler[:, 0]).max() < 1e-6
    assert result.rotor_speed[-1].mean() == pytest.approx(speed, rel=1e-3)
    assert metrics(result).position_error_peak_held < 0.1


def test_the_turbulence_scenario_holds_position_and_is_repeatable():
    chosen = SCENARIOS["turbulence"]
    assert chosen.wind.turbulence == Turbulence(TURBULENCE_LEVELS["LIGHT"], seed=1)
    result = run_closed_loop(chosen)
    m = metrics(result)
    assert result.status is ExitStatus.COMPLETED and m.attitude_held and m.altitude_held
    assert m.position_error_peak_held < 0.5 and m.max_tilt_deg < 25.0
    # the gusts did move it, and one seed is one flight
    assert m.position_error_rms > 0.02 and m.roll_pitch_error_peak_deg > 2.0
    again = run_closed_loop(chosen)
    np.testing.assert_array_equal(again.position, result.position)
    other = run_closed_loop(replace(chosen, wind=replace(chosen.wind, turbulence=Turbulence(
        TURBULENCE_LEVELS["LIGHT"], seed=2))))  # fmt: skip
    assert np.abs(other.position - result.position).max() > 0.01


def test_the_command_line_wind_and_turbulence_reach_the_run(capsys, tmp_path):
    quad = str(without_pack(AIRFRAMES / "quad_x.toml", tmp_path))
    assert main(["sim", quad, "--scenario", "roll_step", "--wind", "2,-1,0.5",
                 "--turbulence", "severe", "--json"]) == 0  # fmt: skip
    report = json.loads(capsys.readouterr().out)
    assert report["wind"] == {
        "steady": [2.0, -1.0, 0.5],
        "turbulence": {"wind_speed_20ft": TURBULENCE_LEVELS["SEVERE"], "seed": 0,
                       "altitude": 10.0, "airspeed": math.sqrt(5.25)},
    }  # fmt: skip
    assert main(["sim", quad, "--scenario", "turbulence", "--turbulence", "0", "--wind",
                 "0,0,0", "--json"]) == 0  # fmt: skip
    calm = json.loads(capsys.readouterr().out)
    assert calm["wind"] == {"steady": [0.0, 0.0, 0.0], "turbulence": None}
    assert calm["metrics"]["position_error_peak_held"] < 1e-3  # nothing moves it
    assert main(["sim", quad, "--scenario", "turbulence", "--turbulence", "7.5", "--json"]) == 0
    kept = json.loads(capsys.readouterr().out)["wind"]  # the scenario's seed and wind stay
    assert kept["steady"] == [4.0, 3.0, 0.0] and kept["turbulence"]["seed"] == 1
    assert kept["turbulence"]["wind_speed_20ft"] == 7.5


@pytest.mark.parametrize(
    "arguments, message",
    [
        (["--wind", "1,2"], "argument --wind: want VX,VY,VZ in m/s, got '1,2'"),
        (["--wind", "1,nan,0"], "argument --wind: must be finite, got '1,nan,0'"),
        (["--turbulence", "gusty"], "argument --turbulence: want LIGHT|MODERATE|SEVERE or W20"),
        (["--turbulence", "-3"], "argument --turbulence: want LIGHT|MODERATE|SEVERE or W20"),
    ],
)
def test_bad_wind_options_exit_2_with_one_message(capsys, arguments, message):
    with pytest.raises(SystemExit) as exit_info:
        main(["sim", str(FX6), "--scenario", "hover", *arguments])
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err


def test_wind_options_are_refused_in_the_open_loop(capsys, tmp_path):
    speeds = tmp_path / "speeds.csv"
    speeds.write_text("t,mid_right\n0,0\n")
    assert main(["sim", str(FX6), "--open-loop", str(speeds), "--turbulence", "light"]) == 2
    assert "--turbulence: for --scenario only, not with --open-loop" in capsys.readouterr().err
