"""The closed loop: controller -> C++ mixer -> C++ plant at a fixed control rate.

Each cycle reads the true state (ideal sensors, or with the seeded noise of a
PlantVariation, variation.py), runs the controller's law in C++ (`_core.ControlLaw`,
mixer_sim/control_law.hpp, whose oracle is control_law.control_step), mixes the command with
the C++ mixer (`mix_one`, docs/mixer.md) and steps the C++ plant (sim/plant.py) over the
control period, in substeps of at most PLANT_DT. The run is bounded: a cycle
count fixed before it starts, and it stops early when the vehicle hits the ground or leaves
the flight envelope. The wind (scenario.wind: steady, plus Dryden turbulence drawn per
cycle before the run, wind.py) is held over each cycle. Everything is recorded into
preallocated arrays. Docs:
docs/simulation.md (closed loop); frames and quaternions: docs/conventions.md.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _core
from ..airframe import Airframe, Vector
from ..allocation import hover_solution
from ..mixer import MixerSettings, cpp_mixer, failover_mixer
from ..tables import MixerTables, check_cpp_usable, failure_tables, mixer_tables
from .controller import Controller, ControllerGains, Setpoint, Target
from .flight_battery import BATTERY_EVERY, FlightBattery
from .flyable import LoopScales, check_flyable
from .integrate import initial_state
from .motor import MotorModel
from .plant import CppPlant
from .rotation import euler_from_quaternion
from .scenarios import MotorFailure, Scenario
from .variation import PlantVariation
from .vehicle import VehicleModel, VehicleState
from .wind import wind_series
from .yaw_release import released_yaw

PLANT_DT = 1e-3  # s, the largest plant step
RATE_RANGE = (250.0, 1000.0)  # Hz
MAX_CYCLES = 1_000_000  # a bound on every run (1000 s at 1 kHz, about 250 MB recorded)
PROGRESS_EVERY = 1000  # cycles between progress reports
GROUND = 0.0  # m, earth z of the ground
ENVELOPE_SPEED, ENVELOPE_RATE, ENVELOPE_DISTANCE = 100.0, 100.0, 1e4  # m/s, rad/s, m


class ExitStatus(Enum):
    """How a run ended; the values are sentences for reports."""

    COMPLETED = "the scenario ran to its end"
    CRASHED = "the vehicle hit the ground"
    DIVERGED = "the state became non-finite or left the flight envelope"


@dataclass(frozen=True, eq=False)
class ClosedLoopResult:
    """K samples, one per control cycle, at `times` (s, the cycle start).

    State (earth frame, SI): position, velocity (K x 3), quaternion q_world_body (K x 4),
    angular_velocity (K x 3, body), rotor_speed (K x N, rad/s); the controller's
    desired_attitude (K x 4) and position_setpoint (K x 3), attitude_mode (K, bool: the
    horizontal position was not controlled); the mixer's outputs (K x N), achieved,
    unallocated (K x M, command units) and saturation (K x M, -1/0/+1). The rows of a
    cycle that ended the run early hold its state and NaN mixer values.
    """

    scenario: Scenario
    status: ExitStatus
    airframe: Airframe
    tables: MixerTables
    times: Vector
    position: Vector
    velocity: Vector
    quaternion: Vector
    angular_velocity: Vector
    rotor_speed: Vector
    desired_attitude: Vector
    position_setpoint: Vector
    attitude_mode: NDArray[np.bool_]
    outputs: NDArray[np.float32]
    achieved: NDArray[np.float32]
    unallocated: NDArray[np.float32]
    saturation: NDArray[np.int8]
    battery: Vector | None = None  # K x 3: charge, voltage (V), omega_max share; None: no pack

    @property
    def euler(self) -> Vector:
        """[roll, pitch, yaw] in rad (K x 3), for plots."""
        return np.array([euler_from_quaternion(q) for q in self.quaternion]).reshape(-1, 3)


@dataclass(frozen=True)
class _Event:
    """What changes at a cycle: a setpoint, the total disturbance, or a motor fails."""

    cycle: int
    setpoint: Setpoint | None = None
    disturbance: tuple[Vector, Vector] | None = None
    failure: MotorFailure | None = None


@dataclass(eq=False)
class _Flight:
    scenario: Scenario
    airframe: Airframe
    tables: MixerTables
    controller: Controller
    law: _core.ControlLaw
    mixer: _core.Mixer | _core.FailoverMixer
    plant: CppPlant
    cycles: int
    held: dict[int, float] = field(default_factory=dict)  # rotor -> its frozen command
    stopped: set[int] = field(default_factory=set)  # the rotors the mixer is told of
    allocation: Vector | None = None  # the plant's Gamma_B once a rotor has lost thrust
    released_yaw: float | None = None  # the yaw command once the heading is given up
    winds: Vector | None = None  # cycles x 3, m/s, earth frame: a turbulent wind per cycle
    noise: Vector | None = None  # cycles x 13: sensor noise on the state the controller sees
    pack: FlightBattery | None = None  # the airframe's battery, if it has one


def run_closed_loop(
    scenario: Scenario,
    progress: Callable[[float], None] | None = None,
    variation: PlantVariation | None = None,
) -> ClosedLoopResult:
    """Fly a scenario; `progress` is told the fraction done every PROGRESS_EVERY cycles;
    `variation`: the plant and sensors differ from what the controller knows.

    Raises ValueError for a scenario that cannot be flown (rate, airframe, no hover).
    """
    flight = _prepare(scenario, variation)
    events = _events(scenario, flight.cycles)
    rows, m = flight.cycles, len(flight.tables.axes)
    n = flight.airframe.rotor_count
    state = np.zeros((rows, 13 + n))
    record = (np.full((rows, n), np.nan, np.float32), np.full((rows, m), np.nan, np.float32),
              np.full((rows, m), np.nan, np.float32), np.zeros((rows, m), np.int8),
              np.zeros((rows, 4)))  # fmt: skip
    status, samples = _fly(flight, events, state, record, progress)
    return _result(flight, events, status, state[:samples], [r[:samples] for r in record])


def check_loop_flyable(airframe: Airframe, step: float = PLANT_DT) -> None:
    """AirframeError unless this loop's plant, stepped by `step` (s), can fly the airframe
    (sim/flyable.py; the open loop asks too, with its own step)."""
    check_flyable(airframe, LoopScales(step, ENVELOPE_SPEED, ENVELOPE_RATE,
                                       MAX_CYCLES / RATE_RANGE[1]))  # fmt: skip


def _prepare(scenario: Scenario, variation: PlantVariation | None = None) -> _Flight:
    cycles = round(scenario.duration * scenario.rate)
    if not (RATE_RANGE[0] <= scenario.rate <= RATE_RANGE[1] and 0 < cycles <= MAX_CYCLES):
        raise ValueError(
            f"scenario {scenario.name!r}: the rate must be in {RATE_RANGE[0]:g}-"
            f"{RATE_RANGE[1]:g} Hz and the duration give 1-{MAX_CYCLES} cycles"
        )
    if not scenario.setpoints or scenario.setpoints[0].time != 0.0:
        raise ValueError(f"scenario {scenario.name!r}: the first setpoint must be at 0 s")
    airframe = scenario.loaded_airframe()
    for failure in scenario.failures:
        failure.check(airframe.rotor_count, airframe.source_file)
    tables = mixer_tables(airframe)
    check_cpp_usable(tables, airframe.source_file)
    check_loop_flyable(airframe)
    gains = replace(ControllerGains.from_airframe(airframe), max_climb=scenario.climb_speed)
    controller = Controller.from_airframe(airframe, tables, gains)
    settings = MixerSettings(algorithm=scenario.algorithm)
    mixer = (failover_mixer(tables, failure_tables(airframe, tables), settings)
             if scenario.failure_tables else cpp_mixer(tables, settings))  # fmt: skip
    model = VehicleModel.from_airframe(airframe)
    plant = CppPlant(model if variation is None else variation.apply(model),
                     MotorModel.from_airframe(airframe))  # fmt: skip
    plant.set_state(_start(airframe, plant.model, scenario))
    winds = None if scenario.wind.calm else wind_series(scenario.wind, 1.0 / scenario.rate,
                                                         cycles)  # fmt: skip
    if winds is not None:
        plant.core.set_wind(winds[0])
        winds = None if scenario.wind.turbulence is None else winds  # steady: set once
    noise = None if variation is None or variation.noise is None else (
        variation.noise.series(cycles))  # fmt: skip
    pack = None if airframe.battery is None else FlightBattery(airframe, cycles,
                                                               1.0 / scenario.rate)  # fmt: skip
    return _Flight(scenario, airframe, tables, controller, control_law(controller), mixer,
                   plant, cycles, winds=winds, noise=noise, pack=pack)  # fmt: skip


def control_law(c: Controller) -> _core.ControlLaw:
    """The C++ twin of control_law.control_step for this controller's data."""
    g = c.gains
    gains = [g.rate, g.rate_integral, g.attitude, g.yaw_attitude, g.velocity,
             g.velocity_integral, g.position, g.max_tilt, g.max_rate, g.max_yaw_rate,
             g.max_speed, g.max_climb, g.max_descent, g.min_thrust]  # fmt: skip
    return _core.ControlLaw(c.mass, c.gravity, list(c.inertia), gains,
                            [k for k, _ in c.source], [s for _, s in c.source],
                            list(c.sat_index), c.fully_actuated, c.lateral_force,
                            c.yaw_acceleration)  # fmt: skip


def set_target(law: _core.ControlLaw, target: Target) -> None:
    """Give the C++ law a Target (sim/controller.py)."""
    law.set_target(list(target[:8]), None if target.q_fixed is None else list(target.q_fixed))


def _start(airframe: Airframe, model: VehicleModel, scenario: Scenario) -> VehicleState:
    """Hovering at the first setpoint, level, rotors at the hover speeds."""
    hover = hover_solution(airframe)
    if not hover.feasible:
        raise ValueError(f"{airframe.source_file}: cannot start hovering: {hover.reason}")
    first = scenario.setpoints[0]
    return initial_state(model, position=np.array(first.position),
                         euler=np.array([0.0, 0.0, math.radians(first.yaw_deg)]),
                         rotor_speed=np.array(hover.omega))  # fmt: skip


def _events(scenario: Scenario, cycles: int) -> list[_Event]:
    """All changes of the run in cycle order (times rounded to the nearest cycle)."""

    def cycle(time: float) -> int:
        return min(max(round(time * scenario.rate), 0), cycles)

    events = [_Event(cycle(c.time), setpoint=c.setpoint()) for c in scenario.setpoints]
    events += [_Event(cycle(f.time), failure=f) for f in scenario.failures]
    pulses = [(cycle(p.start), cycle(p.start + p.duration), p) for p in scenario.disturbances]
    for boundary in sorted({c for start, end, _ in pulses for c in (start, end)}):
        active = [p for start, end, p in pulses if start <= boundary < end]
        force = np.sum([p.force_world for p in active], axis=0) if active else np.zeros(3)
        torque = np.sum([p.torque_body for p in active], axis=0) if active else np.zeros(3)
        pair = (np.asarray(force, np.float64), np.asarray(torque, np.float64))
        events.append(_Event(boundary, disturbance=pair))
    return sorted(events, key=lambda e: e.cycle)  # stable: setpoints first at equal cycles


def _apply(flight: _Flight, event: _Event, command: Vector) -> Target | None:
    """Carry out an event's disturbance or failure (`command`: the motor commands sent
    last); the new target of a setpoint."""
    if event.disturbance is not None:
        flight.plant.core.set_disturbance(*event.disturbance)
    failure = event.failure
    if failure is not None and failure.kind == "partial":
        base = flight.plant.model.B_wrench_u if flight.allocation is None else flight.allocation
        flight.allocation = base.copy()
        flight.allocation[:, failure.motor] *= failure.remaining
        flight.plant.core.set_allocation(flight.allocation)
    elif failure is not None:
        flight.held[failure.motor] = 0.0 if failure.kind == "stop" else float(
            command[failure.motor])  # fmt: skip
    if failure is not None and failure.kind == "stop":
        flight.stopped.add(failure.motor)
        flight.mixer.set_stopped([k in flight.stopped for k in range(flight.airframe.rotor_count)])
        flight.released_yaw = released_yaw(flight.airframe, flight.stopped)
    return None if event.setpoint is None else Target.of(event.setpoint)


def _fly(
    flight: _Flight,
    events: list[_Event],
    state: Vector,
    record: tuple[NDArray[np.float32], NDArray[np.float32], NDArray[np.float32],
                  NDArray[np.int8], Vector],
    progress: Callable[[float], None] | None,
) -> tuple[ExitStatus, int]:  # fmt: skip
    """The hot loop; returns how it ended and the number of samples recorded."""
    core, mixer, law = flight.plant.core, flight.mixer, flight.law
    outputs, achieved, unallocated, saturation, desired = record
    dt = 1.0 / flight.scenario.rate
    steps = max(1, math.ceil(dt / PLANT_DT - 1e-9))
    pending, held = list(reversed(events)), flight.held
    set_target(law, Target.of(Setpoint()))
    speed2, rate2 = ENVELOPE_SPEED**2, ENVELOPE_RATE**2
    y = np.zeros(flight.airframe.rotor_count)  # the motor commands sent to the plant
    command = np.zeros(len(flight.tables.axes))  # the controller's, table axis order
    winds, noise, pack = flight.winds, flight.noise, flight.pack
    seen = np.zeros(state.shape[1])  # the state with sensor noise
    axes = flight.tables.axes
    yaw_axis = axes.index("yaw") if "yaw" in axes else -1  # read only once the yaw is released
    for k in range(flight.cycles):
        while pending and pending[-1].cycle <= k:
            target = _apply(flight, pending.pop(), y)
            if target is not None:
                set_target(law, target)
        row = state[k]
        core.read_state(row)
        x = row.tolist()
        if not (GROUND < x[2] < ENVELOPE_DISTANCE and abs(x[0]) + abs(x[1]) < ENVELOPE_DISTANCE
                and x[3] * x[3] + x[4] * x[4] + x[5] * x[5] < speed2
                and x[10] * x[10] + x[11] * x[11] + x[12] * x[12] < rate2):  # fmt: skip
            return _ending(x), k + 1
        if noise is not None:
            seen[:13] = row[:13] + noise[k]
            seen[6:10] /= math.sqrt(float(seen[6:10] @ seen[6:10]))
        law.step(row if noise is None else seen, dt, command, desired[k])
        if flight.released_yaw is not None:  # the heading is given up (yaw_release.py)
            command[yaw_axis] = flight.released_yaw
        out = mixer.mix_one(command, dt)
        y[:] = outputs[k] = out.outputs
        achieved[k], unallocated[k] = out.achieved, out.unallocated
        saturation[k] = out.saturation
        law.set_saturation(out.saturation, out.motor_limit)
        for motor, value in held.items():
            y[motor] = value  # the physical failure, whatever the mixer was told
        if winds is not None:
            core.set_wind(winds[k])
        if pack is not None and k % BATTERY_EVERY == 0:
            core.set_speed_scale(pack.update(k, row))  # the sag, from the speeds at k
        core.step_commands(y, dt / steps, steps)
        if progress is not None and k % PROGRESS_EVERY == 0:
            progress(k / flight.cycles)
    return ExitStatus.COMPLETED, flight.cycles


def _ending(x: list[float]) -> ExitStatus:
    finite = all(math.isfinite(v) for v in x)
    return ExitStatus.CRASHED if finite and x[2] <= GROUND else ExitStatus.DIVERGED


def _result(
    flight: _Flight, events: list[_Event], status: ExitStatus, state: Vector,
    record: list[NDArray[Any]],
) -> ClosedLoopResult:  # fmt: skip
    samples = state.shape[0]
    setpoint = np.zeros((samples, 3))
    attitude_mode = np.zeros(samples, dtype=bool)
    for event in events:
        if event.setpoint is not None:
            setpoint[event.cycle :] = event.setpoint.position
            attitude_mode[event.cycle :] = event.setpoint.attitude is not None
    return ClosedLoopResult(
        flight.scenario, status, flight.airframe, flight.tables,
        np.arange(samples) / flight.scenario.rate, state[:, 0:3], state[:, 3:6],
        state[:, 6:10], state[:, 10:13], state[:, 13:], record[4], setpoint, attitude_mode,
        record[0], record[1], record[2], record[3],
        battery=None if flight.pack is None else flight.pack.series(samples),
    )  # fmt: skip
