"""The `analyze` report of one airframe: a JSON-ready dict (keys in docs/cli.md) and its
readable text form."""

from __future__ import annotations

import sys
from typing import Any

from ..airframe import Airframe
from ..common.errors import AirframeError
from .acai import acai
from .actuators import actuators
from .authority import hover_ranges, level_yaw_range, max_lift, yaw_versus_thrust
from .failures import FailureCase, failure_cases
from .zonotope import volume


def _interval(span: tuple[float, float] | None) -> list[float] | None:
    return None if span is None else [span[0], span[1]]


def _failure(airframe: Airframe, case: FailureCase) -> dict[str, Any]:
    names = [airframe.rotor_names[i] for i in case.failed]
    head: dict[str, Any] = (
        {"rotor": case.failed[0] + 1, "name": names[0]}
        if len(case.failed) == 1
        else {"rotors": [i + 1 for i in case.failed], "names": names}
    )
    return {
        **head, "rank": case.rank, "hover_attainable": case.hover_attainable,
        "zero_torque_hover": case.zero_torque_hover, "acai": case.acai,
        "max_lift_zero_torque": case.max_lift_zero_torque,
        "yaw_interval": _interval(case.yaw_interval),
    }  # fmt: skip


def _hover(airframe: Airframe) -> dict[str, Any] | None:
    act = actuators(airframe)
    if act.weight is None:
        return None
    ranges = hover_ranges(act)
    return {
        "weight": act.weight,
        "attainable": level_yaw_range(act) is not None,
        "zero_torque": ranges["tau_x"] is not None,
        **{axis: _interval(span) for axis, span in ranges.items()},
    }


def check_weight(airframe: Airframe) -> None:
    """A weight beyond 1/eps (2^52) times the rotors' full thrust leaves the thrust lost in
    its rounding (W - T == W): the hover point's distance is then only the weight, its
    square overflows in the LPs and the ACAI comes out -inf. One clean error instead."""
    if airframe.body is None:
        return
    thrust = sum(r.k_f * max(abs(r.omega_min), r.omega_max) ** 2 for r in airframe.rotors)
    if airframe.body.weight * sys.float_info.epsilon > thrust:
        raise AirframeError(airframe.source_file, f"the weight {airframe.body.weight:.3g} N is "
                            f"over 2^52 times the rotors' full thrust {thrust:.3g} N: nothing "
                            "to analyse (cannot hover)", key="body.mass")  # fmt: skip


def analysis_report(airframe: Airframe, pairs: bool = False) -> dict[str, Any]:
    """Everything `mixer-py analyze --json` prints (docs/cli.md)."""
    check_weight(airframe)
    act = actuators(airframe)
    yaw = yaw_versus_thrust(act)
    report: dict[str, Any] = {
        "name": airframe.name,
        "source_file": airframe.source_file,
        "frame": "flu",
        "rotor_names": airframe.rotor_names,
        "rank": act.rank,
        "attainable": {
            "force_volume": volume(act.attainable((0, 1, 2))),
            "torque_volume": volume(act.attainable((3, 4, 5))),
        },
        "acai": acai(act),
        "hover": _hover(airframe),
        "max_lift_zero_torque": max_lift(act),
        "yaw_at_full_thrust": {"thrust": yaw[-1].thrust, "tau_z": _interval(yaw[-1].tau_z)},
        "yaw_versus_thrust": [{"thrust": y.thrust, "tau_z": _interval(y.tau_z)} for y in yaw],
        "failures": [_failure(airframe, c) for c in failure_cases(airframe, 1)],
    }
    if pairs:
        report["pair_failures"] = [_failure(airframe, c) for c in failure_cases(airframe, 2)]
    return report


def _span(span: list[float] | None, unit: str) -> str:
    return "none" if span is None else f"[{span[0]:+.4g}, {span[1]:+.4g}] {unit}"


def _number(value: float | None, fmt: str = ".4g") -> str:
    return "n/a" if value is None else format(value, fmt)


def _failure_rows(cases: list[dict[str, Any]]) -> list[str]:
    lines = [
        f"    {'lost':<26}{'rank':>5}{'hover':>7}{'0-torque':>10}{'ACAI':>11}"
        f"{'lift 0-torque N':>17}  yaw at level hover N*m"
    ]
    for case in cases:
        label = case.get("name") or "+".join(case["names"])
        flags = [("yes" if f else "no") if f is not None else "n/a"
                 for f in (case["hover_attainable"], case["zero_torque_hover"])]  # fmt: skip
        lines.append(
            f"    {label:<26}{case['rank']:>5}{flags[0]:>7}{flags[1]:>10}"
            f"{_number(case['acai']):>11}{case['max_lift_zero_torque']:>17.4g}  "
            + _span(case["yaw_interval"], "")
        )
    return lines


def analysis_text(report: dict[str, Any]) -> str:
    """The readable summary printed by `mixer-py analyze`."""
    volumes = report["attainable"]
    lines = [
        f"{report['name']}  ({report['source_file']})",
        f"  rank {report['rank']}; attainable set volumes: force {volumes['force_volume']:.4g}"
        f" N^3, torque {volumes['torque_volume']:.4g} (N*m)^3",
        f"  ACAI (Du et al.): {_number(report['acai'])}  (N, N*m; < 0: cannot hover)",
    ]
    hover = report["hover"]
    if hover is None:
        lines.append("  hover: n/a (no body, so no weight)")
    else:
        lines.append(
            f"  level hover at {hover['weight']:.4g} N: "
            + ("attainable with zero torque" if hover["zero_torque"] else
               "attainable only while yawing" if hover["attainable"] else "not attainable")
        )  # fmt: skip
        for axis, unit in (("tau_x", "N*m"), ("tau_y", "N*m"), ("tau_z", "N*m"),
                           ("fx", "N"), ("fy", "N")):  # fmt: skip
            lines.append(f"    {axis:<6} available while hovering: {_span(hover[axis], unit)}")
    lines.append(f"  largest lift with zero torque: {report['max_lift_zero_torque']:.4g} N")
    full = report["yaw_at_full_thrust"]
    lines.append(f"  yaw at full thrust ({full['thrust']:.4g} N): {_span(full['tau_z'], 'N*m')}")
    lines.append("  single rotor failures:")
    lines.extend(_failure_rows(report["failures"]))
    if "pair_failures" in report:
        lines.append("  rotor pair failures:")
        lines.extend(_failure_rows(report["pair_failures"]))
    return "\n".join(lines)
