"""A battery under load: open-circuit voltage, sag, the reachable rotor speed and the
discharge at a constant power (docs/simulation.md, "Battery").

Pack: OCV(s) = cells * the cell curve interpolated linearly at state of charge s in [0, 1];
R = cells * the cell resistance. At an electrical power P (W) the current solves
P = (OCV - I R) I, I = (OCV - sqrt(OCV^2 - 4 R P)) / (2 R) (P / OCV when R = 0); no real
root means the pack cannot deliver P. The terminal voltage V = OCV - I R sets the reachable
speed: omega_max scales with V / V_ref (a motor's no-load speed is K_v V), V_ref the
terminal voltage of the full pack at the hover load, at which the airframe's omega_max is
taken (capped at 1: a lighter load does not raise it). The charge falls at ds/dt = -I / Q,
Q = capacity_mAh * 3.6 A s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..airframe.model import BatteryPack

ENDURANCE_SAMPLES = 4001  # states of charge on which the discharge is integrated


def open_circuit_voltage(pack: BatteryPack, charge: float) -> float:
    """Pack OCV in V at state of charge `charge` (clamped into [0, 1])."""
    curve = pack.open_circuit_voltage
    position = min(max(charge, 0.0), 1.0) * (len(curve) - 1)
    k = min(int(position), len(curve) - 2)
    return pack.cells * (curve[k] + (position - k) * (curve[k + 1] - curve[k]))


def load_current(pack: BatteryPack, charge: float, power: float) -> float | None:
    """Current in A drawn at electrical power `power` W (>= 0); None: beyond the pack."""
    ocv, resistance = open_circuit_voltage(pack, charge), pack.resistance
    if resistance == 0.0:
        return power / ocv
    discriminant = ocv * ocv - 4.0 * resistance * power
    if discriminant < 0.0:
        return None
    return (ocv - math.sqrt(discriminant)) / (2.0 * resistance)


@dataclass(frozen=True)
class BatteryPoint:
    """The pack at one state of charge under a load: V, A, and omega_max's scale."""

    charge: float
    open_circuit_voltage: float
    voltage: float
    current: float
    speed_scale: float


def battery_point(
    pack: BatteryPack, charge: float, power: float, reference: float
) -> BatteryPoint | None:
    """The pack at `charge` delivering `power` W, omega_max scaled by V / `reference` (V);
    None when it cannot."""
    current = load_current(pack, charge, power)
    if current is None:
        return None
    ocv = open_circuit_voltage(pack, charge)
    voltage = ocv - current * pack.resistance
    return BatteryPoint(charge, ocv, voltage, current, min(voltage / reference, 1.0))


def reference_voltage(pack: BatteryPack, hover_power: float) -> float | None:
    """V_ref: the full pack's terminal voltage at the hover power (W); None: beyond it."""
    current = load_current(pack, 1.0, hover_power)
    return None if current is None else pack.full_voltage - current * pack.resistance


@dataclass(frozen=True)
class Discharge:
    """A constant-power discharge from full: endurance in s, to the usable charge or to
    `limit_charge`, where the sagging pack could no longer hold the load (`limited`)."""

    endurance: float
    end_charge: float
    limited: bool


def discharge(pack: BatteryPack, power: float, needed_scale: float = 0.0) -> Discharge:
    """Seconds at `power` W from full until the usable capacity is spent, or earlier when
    the pack cannot give the power or omega_max's scale falls below `needed_scale` (the
    largest hover speed / omega_max), omega_max at V_ref of `power`: t = integral of
    Q / I(s) ds, trapezoidal."""
    reference = reference_voltage(pack, power)
    if reference is None:
        return Discharge(0.0, 1.0, True)
    floor = 1.0 - pack.usable_fraction
    charges = np.linspace(1.0, floor, ENDURANCE_SAMPLES)
    currents = []
    for charge in charges:
        point = battery_point(pack, float(charge), power, reference)
        if point is None or point.speed_scale < needed_scale:
            break
        currents.append(point.current)
    count = len(currents)
    if count < 2:
        return Discharge(0.0, 1.0, True)
    inverse = pack.capacity_mah * 3.6 / np.array(currents)  # s per unit of charge
    step = float(charges[0] - charges[1])
    seconds = float(step * (inverse.sum() - 0.5 * (inverse[0] + inverse[-1])))
    return Discharge(seconds, float(charges[count - 1]), count < ENDURANCE_SAMPLES)


class BatteryState:
    """A pack drained step by step in a simulation (sim/loop.py). reference: V_ref in V
    (None: the terminal voltage of the first drain, a run starting full at hover)."""

    def __init__(
        self, pack: BatteryPack, charge: float = 1.0, reference: float | None = None
    ) -> None:
        self.pack = pack
        self.charge = charge
        self.voltage = open_circuit_voltage(pack, charge)
        self.reference = reference
        self.depleted = False

    def drain(self, power: float, seconds: float) -> float:
        """Deliver `power` W for `seconds` s; returns omega_max's scale min(V / V_ref, 1)
        (0 when the pack cannot deliver: the motors stop)."""
        current = load_current(self.pack, self.charge, power)
        if current is None:
            self.depleted, self.voltage = True, 0.0
            return 0.0
        self.voltage = open_circuit_voltage(self.pack, self.charge) - current * self.pack.resistance
        self.charge -= current * seconds / (self.pack.capacity_mah * 3.6)
        if self.reference is None:
            self.reference = self.voltage
        return min(self.voltage / self.reference, 1.0)
