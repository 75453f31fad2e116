"""The numpy reference of the prioritized allocator against the LP oracle
(tests/lp_oracle.py, written from docs/prioritized.md alone): on 2,000 or more random
saturating demands per airframe, spread over healthy and every single failed rotor,
budgets 0, 0.5, 1 and yaw reserves 0, 0.2, every level's value equals the oracle's
within 1e-4, every scale lies in [0, 1] with the group's direction kept, yaw is never
reversed, thrust never exceeds T_hi, the outputs stay inside their limits and are the
tie-break output of the optimum. Smaller sweeps: other group orders, and idle floors
(the T_0 rule; the clip fallback flagged allocation_infeasible)."""

from __future__ import annotations

import math
import zlib
from dataclasses import replace
from functools import cache
from typing import Any, NamedTuple

import numpy as np
import pytest

from conftest import AIRFRAMES, PX4_GEOMETRIES
from lp_oracle import DEFAULT_ORDER, Optimum, Table, levels_of, motor_limits, prioritized_optimum
from lp_oracle import saturating_demands as draw_demands
from mixer_py import load_airframe, mixer_tables
from mixer_py.mixer import ReferenceResult, reference_mix
from mixer_py.sim.loop import run_closed_loop
from mixer_py.sim.scenarios import MotorFailure, scenario
from mixer_py.tables import MixerTables

AIRFRAME_FILES = {
    "quad_x": AIRFRAMES / "quad_x.toml",
    "fx6": AIRFRAMES / "fx6.toml",
    "octa_x": AIRFRAMES / "octa_x.toml",
    "nfx6": AIRFRAMES / "nfx6.toml",
    "quad_deadcat": PX4_GEOMETRIES / "quad_deadcat.toml",
    "coax_x8": AIRFRAMES / "coax_x8.toml",
    "reversible_quad": AIRFRAMES / "reversible_quad.toml",
    "y6": AIRFRAMES / "y6.toml",  # coaxial pairs: parallel roll, pitch and thrust columns
    "hex_ppnnpn": AIRFRAMES / "hex_ppnnpn.toml",
}
DEMANDS_PER_AIRFRAME = 2000
BUDGETS = (0.0, 0.5, 1.0)
RESERVES = (0.0, 0.2)
LEVEL_TOL = 1e-4  # the bound on every level's value
LIMIT_TOL = 1e-6  # thrust above T_hi, outputs beyond their limits
SCALE_TOL = 1e-7  # a scale beyond [0, 1], a group turned off its direction
LEVELS = ("s_att", "yaw_reserve", "thrust_error", "s_yaw", "s_force")


@cache
def tables_of(name: str) -> MixerTables:
    """Native tables; PX4's deadcat in PX4's own normalization (as a PX4 user has it)."""
    normalization = "px4" if name == "quad_deadcat" else "native"
    return mixer_tables(load_airframe(AIRFRAME_FILES[name]), normalization=normalization)


def table(tables: MixerTables, failed: tuple[int, ...] = (), t_idle: float = 0.0) -> Table:
    lo, hi = motor_limits(tables.output_min, tables.output_max, failed, t_idle)
    return Table(tables.axes, tables.effectiveness, tables.mix, lo, hi)


def prioritized_reference(
    tables: MixerTables, demands: np.ndarray, **options: Any
) -> ReferenceResult:
    """The numpy reference's prioritized mix (failed rotors through `stopped`)."""
    return reference_mix(tables, demands, algorithm="prioritized", **options)


class Case(NamedTuple):
    """One configuration of the sweep, solved by the oracle and by the reference."""

    failed: tuple[int, ...]
    budget: float
    yaw_reserve: float
    table: Table
    demands: np.ndarray
    optimum: Optimum
    result: ReferenceResult


def sweep(name: str) -> list[Case]:
    tables = tables_of(name)
    n = tables.mix.shape[0]
    failures = [(), *((i,) for i in range(n))]
    configs = [(f, b, r) for f in failures for b in BUDGETS for r in RESERVES]
    per_config = math.ceil(DEMANDS_PER_AIRFRAME / len(configs))
    cases = []
    for failed, budget, reserve in configs:
        posed = table(tables, failed)
        seed = zlib.crc32(f"{name}/{failed}/{budget}/{reserve}".encode())
        demands = draw_demands(posed, per_config, seed)
        optimum = prioritized_optimum(posed, demands, budget, reserve)
        stopped = np.isin(np.arange(n), failed)
        result = prioritized_reference(tables, demands, budget=budget, yaw_reserve=reserve,
                                       stopped=stopped)  # fmt: skip
        cases.append(Case(failed, budget, reserve, posed, demands, optimum, result))
    return cases


@pytest.fixture(scope="module", params=sorted(AIRFRAME_FILES))
def cases(request: pytest.FixtureRequest) -> list[Case]:
    return sweep(request.param)


def test_the_sweep_has_2000_saturating_demands_per_airframe(cases):
    assert sum(len(c.demands) for c in cases) >= DEMANDS_PER_AIRFRAME
    for c in cases:
        x = c.demands @ c.table.mix.T
        assert np.all(np.any((x < c.table.lo - 1e-9) | (x > c.table.hi + 1e-9), axis=1))
        assert not c.optimum.infeasible  # no idle: all-zero groups are always attainable


def assert_levels_equal(
    demands, achieved, optimum: Optimum, axes, reserve, context, order=DEFAULT_ORDER
) -> None:
    """Every level's value of the achieved vectors against the oracle's, within 1e-4;
    a skipped level (NaN) must be skipped on both sides."""
    got = levels_of(axes, demands, achieved, reserve, order)
    for level in LEVELS:
        want, have = getattr(optimum, level), getattr(got, level)
        np.testing.assert_array_equal(np.isnan(have), np.isnan(want), err_msg=level)
        error = np.nan_to_num(np.abs(have - want))
        worst = int(np.argmax(error))
        assert error[worst] <= LEVEL_TOL, (
            f"{level}: {have[worst]} against the oracle's {want[worst]} for demand "
            f"{demands[worst].tolist()} ({context})"
        )


def test_every_level_equals_the_oracle(cases):
    for c in cases:
        context = f"failed {c.failed}, budget {c.budget}, yaw reserve {c.yaw_reserve}"
        assert_levels_equal(c.demands, c.result.achieved, c.optimum, c.table.axes,
                            c.yaw_reserve, context)  # fmt: skip


def test_groups_keep_their_direction_with_scales_in_0_1(cases):
    for c in cases:
        got = levels_of(c.table.axes, c.demands, c.result.achieved, c.yaw_reserve)
        for scale in (got.s_att, got.s_yaw, got.s_force):
            assert scale.min() >= -SCALE_TOL and scale.max() <= 1.0 + SCALE_TOL
        assert got.turn.max() <= SCALE_TOL


def test_yaw_is_never_reversed(cases):
    for c in cases:
        yaw = c.table.axes.index("yaw")
        product = np.sign(c.result.achieved[:, yaw]) * np.sign(c.demands[:, yaw])
        wrong = (product < 0) & (np.abs(c.result.achieved[:, yaw]) > 1e-12)
        assert not wrong.any(), c.demands[wrong][:3]


def test_thrust_stays_within_0_and_t_hi(cases):
    for c in cases:
        thrust = c.result.achieved[:, c.table.axes.index("thrust")]
        assert np.all(thrust <= c.optimum.thrust_limit + LIMIT_TOL)
        assert np.all(thrust >= -LIMIT_TOL)


def test_outputs_are_inside_the_limits_and_failed_rotors_output_zero(cases):
    for c in cases:
        assert np.all(c.result.thrust >= c.table.lo - LIMIT_TOL)
        assert np.all(c.result.thrust <= c.table.hi + LIMIT_TOL)
        assert np.all(c.result.outputs[:, list(c.failed)] == 0.0)


def test_outputs_are_the_tie_break_of_the_optimum(cases):
    """u* = argmin ||u - P a*|| over the outputs that achieve a* (docs/prioritized.md)."""
    for c in cases:
        error = np.abs(c.result.thrust - c.optimum.outputs).max(axis=1)
        worst = int(np.argmax(error))
        assert error[worst] <= LEVEL_TOL, (c.demands[worst].tolist(), c.failed, c.budget)


ORDERS = [
    ("quad_x", ("attitude", "yaw", "thrust", "force")),
    ("fx6", ("yaw", "attitude", "thrust", "force")),
    ("nfx6", ("force", "attitude", "thrust", "yaw")),
    ("nfx6", ("attitude", "force", "yaw", "thrust")),
]


@pytest.mark.parametrize(("name", "order"), ORDERS, ids=[f"{n}-{o[0]}-{o[1]}" for n, o in ORDERS])
def test_other_group_orders_equal_the_oracle(name, order):
    tables = tables_of(name)
    posed = table(tables)
    demands = draw_demands(posed, 200, zlib.crc32(f"{name}/{order}".encode()))
    for budget, reserve in ((0.5, 0.2), (1.0, 0.0)):
        optimum = prioritized_optimum(posed, demands, budget, reserve, order)
        result = prioritized_reference(tables, demands, budget=budget, yaw_reserve=reserve,
                                       order=order)  # fmt: skip
        context = f"order {order}, budget {budget}, yaw reserve {reserve}"
        assert_levels_equal(demands, result.achieved, optimum, tables.axes, reserve, context,
                            order)  # fmt: skip


def test_idle_floors_raise_t_hi_to_t0_or_fall_back_to_clip():
    """With idle the least all-zero thrust T_0 > 0 raises T_hi; where a failed rotor
    leaves no all-zero output the answer is clip's, flagged allocation_infeasible (8).
    quad_x without a rotor is such a case (tests/test_lp_oracle.py shows why)."""
    idle, seen = 0.15, set()
    for name in ("quad_x", "fx6", "coax_x8"):
        tables = tables_of(name)
        for failed in ((), (0,)):
            posed = table(tables, failed, t_idle=idle)
            demands = draw_demands(posed, 100, zlib.crc32(f"{name}/idle/{failed}".encode()))
            demands[:20, tables.axes.index("thrust")] = 0.0  # below T_0
            optimum = prioritized_optimum(posed, demands, 0.0)
            stopped = np.isin(np.arange(tables.mix.shape[0]), failed)
            result = prioritized_reference(tables, demands, budget=0.0, idle=idle,
                                           stopped=stopped)  # fmt: skip
            seen.add((bool(failed), optimum.infeasible))
            if optimum.infeasible:
                assert np.all(result.flags & 8)
                np.testing.assert_allclose(result.thrust, optimum.outputs, atol=1e-9)
                continue
            assert optimum.t_zero > idle - 1e-9
            assert not np.any(result.flags & 8)
            context = f"{name}, idle {idle}, failed {failed}"
            assert_levels_equal(demands, result.achieved, optimum, tables.axes, 0.0, context)
    assert seen == {(False, False), (True, True), (True, False)}


# Closed-loop demands NFX6 met with a rotor stopped at 0.5 s and the yaw released (cycle of
# a 2.5 s motor_stop run): no attitude scale above 0 (or only a small one) is attainable.
# After the pivot on a tiny d_j the tableau's rows reach 1e7, so the float64 residue of an
# exact 0 cleared PIVOT_TOL and was pivoted on; the basis went near-singular and the thrust
# level stopped at t = 0 (rotor 2) or left s_att short (rotor 5). reference_simplex.py.
SIM_DEMANDS = [
    (2, 1081, [-0.00013020759797655046, -0.0004125865234527737, -1.0, 7.187824667198583e-05,
               1.0025623708997955e-07, 0.4446278214454651]),
    (2, 1244, [5.419254375738092e-05, 9.277540084440261e-05, -1.0, -0.00037194215110503137,
               -1.3294219570525456e-05, 0.4457762837409973]),
    (2, 1315, [7.981921044120099e-07, 6.403816996680689e-07, -1.0, -0.0003273390466347337,
               -0.00016347442578990012, 0.44616594910621643]),
    (5, 581, [-1.1390810641387361e-06, 1.1894064044781771e-07, -1.0, -4.6559733846152085e-10,
              5.895934407362802e-09, 0.43985074758529663]),
]  # fmt: skip
# |d_g| below which s_g is not compared: under 1e-6 the s_g of an achieved vector is rounding
# over rounding; s_force comes last, and under 1e-3 the oracle's 1e-9 slack on s_yaw alone
# buys more than 1e-4 of it (rotor 0, cycle 1414: |d_force| 4e-4, s_force 1.2e-4 against
# the reference's 0, which is the maximum at the reference's own s_yaw).
POSED = {"s_att": 1e-6, "s_yaw": 1e-6, "s_force": 1e-3}


def certified_better(
    tables: MixerTables, rotor: int, result: ReferenceResult, s_ref: np.ndarray, optimum: Optimum
) -> np.ndarray:
    """Rows where the reference's s_att beats the oracle's by more than LEVEL_TOL with an
    output that proves it attainable: inside the limits to 1e-12, every group's direction
    kept to 1e-15, thrust within max(T_hi, T_0). At most 1 % of the posed rows."""
    limits = table(tables, (rotor,))
    u = result.outputs
    inside = np.all((u >= limits.lo - 1e-12) & (u <= limits.hi + 1e-12), axis=1)
    achieved = u @ tables.effectiveness.T
    levels = levels_of(tables.axes, result.demand, achieved)
    thrust = achieved[:, tables.axes.index("thrust")] <= optimum.thrust_limit + 1e-12
    beaten = (s_ref > optimum.s_att + LEVEL_TOL) & inside & thrust & (levels.turn <= 1e-15)
    posed = np.linalg.norm(result.demand[:, :2], axis=1) >= POSED["s_att"]
    assert np.sum(beaten & posed) <= 0.01 * posed.sum(), np.flatnonzero(beaten & posed)
    return beaten


def assert_sim_levels_equal(rotor: int, demands: np.ndarray, context: str) -> None:
    tables = tables_of("nfx6")
    stopped = np.arange(6) == rotor
    result = prioritized_reference(tables, demands, stopped=stopped)
    optimum = prioritized_optimum(table(tables, (rotor,)), result.demand)
    got = levels_of(tables.axes, result.demand, result.achieved)
    np.testing.assert_allclose(got.thrust_error, optimum.thrust_error, atol=LEVEL_TOL,
                               err_msg=f"thrust, {context}")  # fmt: skip
    # Level 1 where HiGHS stops short: a reference output inside the limits that keeps every
    # direction and beats the oracle's s_att is a certificate that the oracle is not optimal
    # (rotor 2, cycles 794-796 of the run: |d_att| 1.4e-6, s_att 0.02208 against 0.02179,
    # the scale's reduced cost |d_att| times smaller than HiGHS's 1e-10 dual tolerance).
    beaten = certified_better(tables, rotor, result, got.s_att, optimum)
    for level, axes in (("s_att", [0, 1]), ("s_yaw", [2]), ("s_force", [3, 4])):
        posed = np.linalg.norm(result.demand[:, axes], axis=1) >= POSED[level]
        posed &= ~beaten  # later levels too: the oracle kept its own, lower, level 1
        np.testing.assert_allclose(getattr(got, level)[posed], getattr(optimum, level)[posed],
                                   atol=LEVEL_TOL, err_msg=f"{level}, {context}")  # fmt: skip


@pytest.mark.parametrize(("rotor", "cycle", "demand"), SIM_DEMANDS)
def test_closed_loop_demands_with_a_rotor_stopped_keep_every_level(rotor, cycle, demand):
    assert_sim_levels_equal(rotor, np.array([demand]), f"rotor {rotor}, cycle {cycle}")
    result = prioritized_reference(tables_of("nfx6"), [demand], stopped=np.arange(6) == rotor)
    assert result.achieved[0, -1] == pytest.approx(demand[-1], abs=LEVEL_TOL)  # thrust kept


@pytest.mark.parametrize("rotor", range(6))
def test_every_nfx6_single_failure_sim_demand_keeps_every_level(rotor):
    """The demands of a fresh 2.5 s run (rotor stopped at 0.5 s), every cycle after it."""
    chosen = scenario("motor_stop", AIRFRAMES / "nfx6.toml", failures=(MotorFailure(rotor, 0.5),))
    run = run_closed_loop(replace(chosen, duration=2.5, hold_from=1.5))
    after = run.times >= 0.5
    demands = run.achieved[after].astype(np.float64) + run.unallocated[after]
    assert demands.shape[0] >= 1900
    assert_sim_levels_equal(rotor, demands, f"rotor {rotor}, sim")
