"""The airframe's battery in a closed-loop run (sim/loop.py): drained by the electrical
power of the rotors, its sag sets the plant's reachable share of omega_max, against the
terminal voltage of the first update (V_ref: the run starts full, hovering).

Every BATTERY_EVERY control cycles the power k_tau |omega|^3 / efficiency of the rotor
speeds read at that cycle is drawn for the BATTERY_EVERY cycles that follow (the charge
moves by about 1e-5 per update at hover, so the pack's state is held between updates).
"""

from __future__ import annotations

import numpy as np

from ..airframe import Airframe, Vector
from .battery import BatteryState
from .energy import rotor_efficiency

BATTERY_EVERY = 10  # control cycles between battery updates


class FlightBattery:
    """The pack of a run and its record: state of charge, terminal voltage (V) and the
    reachable share of omega_max at each update cycle."""

    def __init__(self, airframe: Airframe, cycles: int, cycle_time: float) -> None:
        if airframe.battery is None:
            raise ValueError(f"{airframe.source_file}: no [battery]")
        self.state = BatteryState(airframe.battery)
        k_tau = np.array([r.k_tau for r in airframe.rotors])
        self.k_tau = k_tau / rotor_efficiency(airframe)  # electrical W per |omega|^3
        self.interval = BATTERY_EVERY * cycle_time
        self.record = np.full((cycles, 3), np.nan)

    def update(self, cycle: int, state_row: Vector) -> float:
        """Drain at the power of the rotor speeds in state_row[13:]; the new speed scale."""
        speeds = np.abs(state_row[13:])
        power = float(self.k_tau @ (speeds * speeds * speeds))
        scale = min(self.state.drain(power, self.interval), 1.0)
        self.record[cycle] = (self.state.charge, self.state.voltage, scale)
        return scale

    def series(self, samples: int) -> Vector:
        """samples x 3: charge, voltage, scale per cycle (each update held until the next)."""
        rows = self.record[:samples]
        written = np.where(np.isnan(rows[:, 0]), 0, np.arange(samples))  # cycle 0 is written
        filled: Vector = rows[np.maximum.accumulate(written)]
        return filled
