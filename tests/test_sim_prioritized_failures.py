"""Software in the loop with the prioritized allocator (issue 9): any single rotor of fx6 and
octa_x stopped mid-hover, the NFX6 roll step, and NFX6 with a stopped rotor judged against
what the attainability analysis (analysis/failures.py) says is possible. Short runs: the
failure at 1 s (NFX6: 0.5 s), 3 s in all, the "held" window the last second."""

from __future__ import annotations

import math
from dataclasses import replace
from functools import cache

import numpy as np
import pytest

from conftest import AIRFRAMES
from lp_oracle import Table, motor_limits, prioritized_optimum
from mixer_py import load_airframe
from mixer_py.analysis import failure_case
from mixer_py.mixer import MixerSettings, mix_commands, reference_mix
from mixer_py.sim.loop import ClosedLoopResult, ExitStatus, run_closed_loop
from mixer_py.sim.metrics import DEPARTURE_TILT_DEG, metrics, step_responses
from mixer_py.sim.scenarios import MotorFailure, scenario
from mixer_py.sim.yaw_release import released_yaw
from mixer_py.tables import mixer_tables


@cache
def motor_stop(airframe: str, rotor: int, at: float = 1.0, duration: float = 3.0) -> (
        ClosedLoopResult):  # fmt: skip
    chosen = scenario("motor_stop", AIRFRAMES / f"{airframe}.toml",
                      failures=(MotorFailure(rotor, at),))  # fmt: skip
    assert chosen.algorithm == "prioritized"  # the default
    return run_closed_loop(replace(chosen, duration=duration, hold_from=duration - 1.0))


@pytest.mark.parametrize("rotor", range(6))
def test_fx6_flies_on_with_any_rotor_stopped(rotor):
    result = motor_stop("fx6", rotor)
    m = metrics(result)
    assert result.status is ExitStatus.COMPLETED
    assert m.attitude_held and m.roll_pitch_error_peak_deg <= 5.0  # over the whole run
    assert m.altitude_loss <= 0.5
    assert np.all(result.outputs[result.times >= 1.0, rotor] == 0.0)  # it did stop


@pytest.mark.parametrize("rotor", range(8))
def test_octa_x_loses_at_most_20_cm_with_any_rotor_stopped(rotor):
    result = motor_stop("octa_x", rotor)
    m = metrics(result)
    assert result.status is ExitStatus.COMPLETED and m.attitude_held
    assert m.altitude_loss <= 0.2


def test_nfx6_roll_step_is_tracked_without_departure():
    """px4 departs here (tests/test_sim_failures.py): the lateral force it asks for exceeds
    what the rotors give; prioritized gives up force before attitude."""
    result = run_closed_loop(scenario("roll_step", AIRFRAMES / "nfx6.toml"))
    m = metrics(result)
    (step,) = step_responses(result)
    assert result.status is ExitStatus.COMPLETED and not m.departed
    assert m.max_tilt_deg < DEPARTURE_TILT_DEG
    assert step.axis == "roll" and step.overshoot_pct <= 20.0 and step.settle_time is not None
    assert math.degrees(result.euler[-1, 0]) == pytest.approx(15.0, abs=0.5)


@pytest.mark.parametrize("rotor", range(6))
def test_nfx6_with_a_stopped_rotor_does_what_the_analysis_says(rotor):
    """The analysis: level hover is attainable, but only with one yaw torque (the interval
    is a point, +-1.39 N*m) and no hover with zero torque exists. So the sim must show:
    the vehicle holds its tilt and altitude and spins up in yaw with that torque's sign
    (the heading is not held); the yaw torque per newton of thrust the mixer delivers is
    the analysis' at hover."""
    airframe = load_airframe(AIRFRAMES / "nfx6.toml")
    case = failure_case(airframe, (rotor,))
    assert case.hover_attainable and not case.zero_torque_hover
    low, high = case.yaw_interval
    assert low == pytest.approx(high, abs=1e-6) and abs(low) > 1.0
    assert released_yaw(airframe, [rotor]) == math.copysign(1.0, low)
    result = motor_stop("nfx6", rotor, at=0.5, duration=2.5)
    m = metrics(result)
    assert result.status is ExitStatus.COMPLETED
    assert m.tilt_held and m.roll_pitch_error_peak_deg <= 1.0 and m.altitude_loss <= 0.3
    assert not m.heading_held
    r = result.angular_velocity[:, 2]
    late = result.times >= 1.5
    assert np.all(np.sign(r[late]) == math.copysign(1.0, low)) and abs(r[-1]) > 10.0
    assert abs(r[-1]) > abs(r[np.argmax(late)])  # still spinning up
    tables = result.tables
    yaw, thrust = (tables.axes.index(a) for a in ("yaw", "thrust"))
    torque = result.achieved[late, yaw] * tables.scales[yaw]
    lift = result.achieved[late, thrust] * tables.scales[thrust]
    # every cycle lifts (degenerate demands once gave all-zero outputs in C++:
    # test_cpp_prioritized_keeps_the_thrust_when_attitude_is_out_of_reach below)
    lifting = lift > 0.0
    assert lifting.all()
    weight = airframe.body.mass * airframe.body.gravity
    assert np.allclose(torque[lifting] / lift[lifting], low / weight, rtol=0.03)


@pytest.mark.parametrize("rotor", [0, 1])
def test_nfx6_holding_its_heading_after_a_failure_gets_no_thrust(rotor):
    """The other half of the analysis: no hover with zero torque (largest such lift 0 N).
    A zero yaw demand at hover thrust: prioritized keeps every direction, so it delivers
    zero yaw and therefore no thrust; the released yaw demand gets the hover thrust."""
    airframe = load_airframe(AIRFRAMES / "nfx6.toml")
    assert failure_case(airframe, (rotor,)).max_lift_zero_torque == 0.0
    tables = mixer_tables(airframe)
    hover = np.zeros(len(tables.axes))
    weight = airframe.body.mass * airframe.body.gravity
    hover[tables.axes.index("thrust")] = weight / tables.scales[tables.axes.index("thrust")]
    released = hover.copy()
    released[tables.axes.index("yaw")] = released_yaw(airframe, [rotor])
    out = mix_commands(tables, [hover, released], MixerSettings("prioritized"), stopped=[rotor])
    thrust = out.achieved[:, tables.axes.index("thrust")] * tables.scales[-1]
    assert thrust[0] == pytest.approx(0.0, abs=1e-3)
    assert thrust[1] == pytest.approx(weight, rel=1e-4)


@pytest.mark.parametrize(("rotor", "demand", "thrust"), [
    # rotor 0 stopped, the yaw released (cycle 1608 of the sim)
    (0, [1.0916099e-06, 1.8919708e-04, -1.0, 3.6966217e-06, 9.0813315e-05, 0.46017712],
     0.46017712),
    # rotor 2 (cycle 1668): a float32 residue of an exact 0 in the row of the fixed s_att
    # was taken as a pivot (bounded_simplex.hpp), and the thrust level stopped at t = 0
    (2, [-1.1013811e-03, -1.3157644e-03, -1.0, -7.7439856e-04, -8.8712422e-04, 0.44699723],
     0.44699723),
])  # fmt: skip
def test_cpp_prioritized_keeps_the_thrust_when_attitude_is_out_of_reach(rotor, demand, thrust):
    """Demands the NFX6 sim met with a rotor stopped and the yaw released: no attitude scale
    above 0 is attainable, the demanded thrust is; the LP oracle, the numpy reference and
    the C++ allocator must all keep it."""
    airframe = load_airframe(AIRFRAMES / "nfx6.toml")
    tables = mixer_tables(airframe)
    stopped = np.arange(6) == rotor
    lo, hi = motor_limits(tables.output_min, tables.output_max, (rotor,))
    optimum = prioritized_optimum(Table(tables.axes, tables.effectiveness, tables.mix, lo, hi),
                                  demand)  # fmt: skip
    assert optimum.s_att[0] == pytest.approx(0.0, abs=1e-6)
    assert optimum.achieved[0, -1] == pytest.approx(thrust, abs=1e-5)
    ref = reference_mix(tables, [demand], algorithm="prioritized", stopped=stopped)
    assert ref.achieved[0, -1] == pytest.approx(thrust, abs=1e-6)
    out = mix_commands(tables, [demand], MixerSettings("prioritized"), stopped=[rotor])
    assert out.achieved[0, -1] == pytest.approx(ref.achieved[0, -1], abs=1e-4)
