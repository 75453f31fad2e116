"""Power and energy of the rotors (the paper's "energy consumption analysis", section 1).

The paper gives no power formula (seed NOTES 6); the shaft power of a rotor is its drag
torque times its speed, P_i = k_tau |omega_i|^3 in W (eq. 19 times omega). The battery
delivers P_shaft / efficiency, the efficiency lumping motor and ESC: each rotor's
(motor_efficiency * esc_efficiency in the airframe), else DEFAULT_EFFICIENCY.
Momentum theory gives the ideal induced power of a rotor of thrust T and disk area A,
T^1.5 / sqrt(2 rho A) with the rotor's own radius; figure of merit = ideal / shaft power.
With the airframe's [battery], the endurance is a discharge at the hover power with the
pack's sag (sim/battery.py). Formulas: docs/simulation.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..airframe import Airframe, Vector
from ..allocation import hover_solution, thrust_to_weight
from ..common.errors import AirframeError
from .battery import BatteryPoint, battery_point, discharge, reference_voltage
from .motor import MotorModel

# Motor (about 0.85-0.9 at hover load for a good outrunner) times ESC (about 0.95):
# 0.8 is the usual planning figure for a small electric multirotor.
DEFAULT_EFFICIENCY = 0.8
DEFAULT_AIR_DENSITY = 1.225  # kg/m^3, ISA sea level
DEFAULT_USABLE_FRACTION = 0.8  # of a LiPo's rated capacity, keeping it healthy


@dataclass(frozen=True)
class Battery:
    """capacity_mah in mAh, voltage in V (nominal), usable_fraction in (0, 1]."""

    capacity_mah: float
    voltage: float
    usable_fraction: float = DEFAULT_USABLE_FRACTION

    def __post_init__(self) -> None:
        ok = self.capacity_mah > 0 and self.voltage > 0 and 0 < self.usable_fraction <= 1
        if not (ok and math.isfinite(self.capacity_mah) and math.isfinite(self.voltage)):
            raise ValueError(f"battery: capacity > 0 mAh, voltage > 0 V, usable in (0, 1]: {self}")

    @property
    def usable_energy(self) -> float:
        """Usable energy in J: mAh / 1000 * 3600 s/h * V * usable fraction."""
        return self.capacity_mah * 3.6 * self.voltage * self.usable_fraction


@dataclass(frozen=True)
class DrainPoint:
    """Hover at one state of charge of the airframe's pack: `label` full, half or empty
    (of the usable charge), the pack there, and the largest throttle speed / reachable
    omega_max (None: the pack cannot hold hover there)."""

    label: str
    battery: BatteryPoint | None
    throttle: float | None


@dataclass(frozen=True)
class HoverPower:
    """Hover at level attitude. Powers in W, time in s; None where an input was not given.

    speed: rotor speeds (rad/s); throttle: speed / omega_max; command: motor command y;
    ideal_power: momentum theory (needs the radius); endurance: needs a battery;
    figure_of_merit and endurance are None too without drag (every k_tau 0: no power).
    radius: the radius used per rotor (m; None where not known); drain: hover as the
    airframe's pack drains (empty without a pack); endurance_limited: the sag ended the
    hover before the usable charge was spent.
    """

    speed: list[float]
    throttle: list[float]
    command: list[float]
    shaft_power: float
    electrical_power: float
    efficiency: float
    ideal_power: float | None
    figure_of_merit: float | None
    endurance: float | None
    thrust_to_weight: float | None
    radius: list[float | None] | None = None
    drain: tuple[DrainPoint, ...] = ()
    endurance_limited: bool = False


# Racing quads reach a thrust-to-weight of 10-15, no multirotor 100; far beyond, the hover
# point sits at a vanishing fraction of omega_max and the endurance grows without bound
# (a mass of 1e-200 kg gave 1e300 minutes): a body that is not this airframe's.
MAX_THRUST_TO_WEIGHT = 1e3


def rotor_efficiency(airframe: Airframe, efficiency: float | None = None) -> Vector:
    """Per rotor motor * ESC efficiency: `efficiency` if given, else the rotor's, else
    DEFAULT_EFFICIENCY."""
    if efficiency is not None:
        return np.full(airframe.rotor_count, efficiency)
    return np.array([DEFAULT_EFFICIENCY if r.efficiency is None else r.efficiency
                     for r in airframe.rotors])  # fmt: skip


def shaft_power(k_tau: Vector, rotor_speed: Vector) -> Vector:
    """Per-rotor shaft power k_tau |omega|^3 in W; rotor_speed (..., N) in rad/s."""
    power: Vector = k_tau * np.abs(rotor_speed) ** 3
    return power


def ideal_induced_power(thrust: Vector, radius: float, air_density: float) -> Vector:
    """Momentum theory, per rotor: T^1.5 / sqrt(2 rho pi r^2) in W (thrust in N, r in m).
    ValueError when the disk area is not a positive float (r = 1e308 overflows it)."""
    area = math.pi * radius * radius  # not radius**2: that raises OverflowError
    if not (math.isfinite(area) and area * air_density > 0.0):
        raise ValueError(f"radius {radius:g} m: the disk area pi r^2 = {area:g} m^2 is unusable")
    power: Vector = np.abs(thrust) ** 1.5 / math.sqrt(2.0 * air_density * area)
    return power


def run_energy(
    times: Vector, rotor_speed: Vector, k_tau: Vector,
    efficiency: float | Vector = DEFAULT_EFFICIENCY,
) -> float:  # fmt: skip
    """Electrical energy in J over sampled speeds (K x N, rad/s at `times` s), trapezoidal;
    efficiency: one for all rotors or one per rotor."""
    power = (shaft_power(k_tau, rotor_speed) / efficiency).sum(axis=1)
    return float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(times)))


def endurance(battery: Battery, electrical_power: float) -> float:
    """Seconds of flight at a constant electrical power (W)."""
    return battery.usable_energy / electrical_power


def hover_power(
    airframe: Airframe,
    *,
    efficiency: float | None = None,
    radius: float | None = None,
    air_density: float = DEFAULT_AIR_DENSITY,
    battery: Battery | None = None,
    thrust_model_factor: float = 0.0,
    default_radius: float | None = None,
) -> HoverPower:
    """Hover power of an airframe (analysis.hover_solution), and its endurance.

    efficiency: for every rotor (None: each rotor's, else DEFAULT_EFFICIENCY); radius: for
    every rotor (None: each rotor's own, else default_radius); battery: a constant-voltage
    battery (None: the airframe's pack, discharged with its sag, if it has one).
    """
    if efficiency is not None and not 0.0 < efficiency <= 1.0:
        raise ValueError(f"efficiency must be in (0, 1], got {efficiency}")
    hover = hover_solution(airframe)
    if not hover.feasible:
        raise ValueError(f"{airframe.source_file}: no hover: {hover.reason}")
    ratio = thrust_to_weight(airframe)
    if ratio is not None and ratio > MAX_THRUST_TO_WEIGHT:
        raise AirframeError(airframe.source_label, f"thrust-to-weight {ratio:.3g} (more than "
                            f"{MAX_THRUST_TO_WEIGHT:g}): the mass, k_f or omega_max is off by "
                            "orders of magnitude; no hover point or endurance to report",
                            key="body.mass")  # fmt: skip
    speed = np.array(hover.omega)
    k_tau = np.array([r.k_tau for r in airframe.rotors])
    shaft_each = shaft_power(k_tau, speed)
    shaft = float(shaft_each.sum())
    if not math.isfinite(shaft) or (shaft == 0.0 and k_tau.any()):
        raise ValueError(f"{airframe.source_file}: the hover shaft power k_tau |omega|^3 is "
                         f"{shaft:g} W: k_f, k_tau or omega_max is out of range")  # fmt: skip
    electrical = float((shaft_each / rotor_efficiency(airframe, efficiency)).sum())
    radii = [radius if radius is not None else default_radius if r.radius is None else r.radius
             for r in airframe.rotors]  # fmt: skip
    ideal = _ideal_power(airframe, speed, radii, air_density)
    motors = MotorModel.from_airframe(airframe, thrust_model_factor)
    merit = None if ideal is None or shaft == 0.0 else ideal / shaft
    pack = airframe.battery if battery is None else None
    drain: tuple[DrainPoint, ...] = ()
    limited, flight = False, None
    if battery is not None and shaft > 0.0:
        flight = endurance(battery, electrical)
    elif pack is not None and shaft > 0.0:
        needed = max(hover.throttle)
        run = discharge(pack, electrical, needed)
        flight, limited = run.endurance, run.limited
        reference = reference_voltage(pack, electrical) or pack.full_voltage
        drain = tuple(
            _drain_point(label, battery_point(pack, charge, electrical, reference), needed)
            for label, charge in (("full", 1.0), ("half", 1.0 - pack.usable_fraction / 2),
                                  ("empty", 1.0 - pack.usable_fraction))
        )  # fmt: skip
    for name, value in (("figure of merit", merit), ("endurance", flight)):
        if value is not None and not math.isfinite(value):
            raise ValueError(f"{airframe.source_file}: the hover {name} is {value:g}: k_f or "
                             "k_tau is out of range (the shaft power is almost 0 W)")  # fmt: skip
    return HoverPower(
        speed=hover.omega,
        throttle=hover.throttle,
        command=[float(y) for y in motors.command_from_speed(speed)],
        shaft_power=shaft,
        electrical_power=electrical,
        efficiency=_overall(rotor_efficiency(airframe, efficiency), shaft, electrical),
        ideal_power=ideal,
        figure_of_merit=merit,
        endurance=flight,
        thrust_to_weight=thrust_to_weight(airframe),
        radius=radii,
        drain=drain,
        endurance_limited=limited,
    )


def _ideal_power(
    airframe: Airframe, speed: Vector, radii: list[float | None], air_density: float
) -> float | None:
    """Momentum theory summed over the rotors, each with its radius; None if one lacks it."""
    if any(r is None for r in radii):
        return None
    thrust = np.array([r.k_f for r in airframe.rotors]) * speed**2  # eq. 17
    try:
        return float(sum(ideal_induced_power(thrust[i : i + 1], float(r), air_density)[0]
                         for i, r in enumerate(radii) if r is not None))  # fmt: skip
    except ValueError as exc:
        raise ValueError(f"{airframe.source_file}: {exc}") from None


def _drain_point(label: str, point: BatteryPoint | None, needed: float) -> DrainPoint:
    """Hover throttle against the reachable omega_max (scale * omega_max) at a charge."""
    if point is None or point.speed_scale <= 0.0:
        return DrainPoint(label, point, None)
    return DrainPoint(label, point, needed / point.speed_scale)


def _overall(each: Vector, shaft: float, electrical: float) -> float:
    """The efficiency of the whole drive: the rotors' one if they share it, else shaft /
    electrical power at hover."""
    if np.all(each == each[0]) or electrical == 0.0:
        return float(each[0])
    return shaft / electrical
