"""Giving up the heading when a failure leaves no level hover without a yaw torque.

With rotors stopped, the attainability analysis (analysis/failures.py) gives the yaw torque
range of level hover (thrust = weight, roll and pitch torque and lateral force zero). When
0 is in it (fx6, octa_x), the controller keeps holding its heading. When it is not (NFX6:
every single failure leaves one yaw torque, +-1.39 N*m), holding the heading means asking
the mixer for a wrench that cannot lift the vehicle: the prioritized allocator keeps every
group's direction, so a zero yaw demand gets zero thrust and the vehicle falls level. A
fault-tolerant controller then lets the yaw go (as in Mueller and D'Andrea's relaxed
hover): it demands the full yaw command of the sign the range has, and the allocator,
which ranks thrust above yaw, scales it down to what hover needs. The vehicle spins up,
with attitude and altitude held: what the analysis says is attainable.
"""

from __future__ import annotations

from collections.abc import Collection

from ..airframe import Airframe
from ..analysis import failure_case


def released_yaw(airframe: Airframe, stopped: Collection[int]) -> float | None:
    """The yaw command (table units, flu: +1 or -1) that lets the heading go with these
    rotors stopped; None: keep holding it (a hover with zero yaw torque exists, or no
    level hover at all, where spinning would not help either)."""
    if not stopped:
        return None
    interval = failure_case(airframe, tuple(sorted(stopped))).yaw_interval
    if interval is None or interval[0] <= 0.0 <= interval[1]:
        return None
    return 1.0 if interval[0] > 0.0 else -1.0
