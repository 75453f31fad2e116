"""The [battery] table of the native format (docs/airframe-format.md): a pack of equal
cells in series, its capacity, internal resistance and open-circuit voltage curve."""

from __future__ import annotations

from itertools import pairwise
from typing import Any

from ..common.numbers import value_number
from .fields import TableReader
from .model import BatteryPack

# Resting (open-circuit) LiPo cell voltage at state of charge 0, 0.1, ..., 1: the table
# widely circulated among RC hobbyists, a typical shape, not a measured curve of one cell.
LIPO_OPEN_CIRCUIT_VOLTAGE = (3.27, 3.61, 3.69, 3.71, 3.73, 3.75, 3.79, 3.83, 3.87, 3.92, 4.20)
DEFAULT_USABLE_FRACTION = 0.8  # of the rated capacity, keeping a LiPo healthy
BATTERY_KEYS = ("cells", "capacity_mAh", "internal_resistance", "usable_fraction",
                "open_circuit_voltage")  # fmt: skip
MAX_CELLS = 100  # far above any multirotor pack (14S), and it bounds the voltage


def read_battery(reader: TableReader) -> BatteryPack:
    """The pack of a [battery] table; every value checked, unknown keys refused (first, so
    that a misspelt required key is named as such, not as missing)."""
    reader.finish(also_allowed=BATTERY_KEYS, known=BATTERY_KEYS)
    cells = reader.value("cells", None)
    if type(cells) is not int or not 1 <= cells <= MAX_CELLS:
        raise reader.error("cells", f"must be a whole number of cells in series, 1-{MAX_CELLS}, "
                           f"got {cells!r}")  # fmt: skip
    capacity = reader.number("capacity_mAh", positive=True)
    resistance = reader.number("internal_resistance", non_negative=True)
    usable = reader.number("usable_fraction", DEFAULT_USABLE_FRACTION, positive=True)
    if usable > 1.0:
        raise reader.error("usable_fraction", f"must be in (0, 1], got {usable:g}")
    curve = _curve(reader, reader.value("open_circuit_voltage", list(LIPO_OPEN_CIRCUIT_VOLTAGE)))
    reader.finish(known=BATTERY_KEYS)
    return BatteryPack(cells, capacity, resistance, usable, curve)


def _curve(reader: TableReader, raw: Any) -> tuple[float, ...]:
    key = "open_circuit_voltage"
    if not isinstance(raw, list) or not 2 <= len(raw) <= 101:
        raise reader.error(key, "must be an array of 2-101 cell voltages (V) at evenly spaced "
                           "states of charge, empty to full")  # fmt: skip
    try:
        volts = tuple(value_number(v) for v in raw)
    except ValueError as exc:
        raise reader.error(key, str(exc)) from None
    if not all(0.0 < v < 1e3 for v in volts):
        raise reader.error(key, "cell voltages must be positive and below 1000 V")
    if any(b < a for a, b in pairwise(volts)):
        raise reader.error(key, "must not fall from empty to full (a non-decreasing curve)")
    return volts
