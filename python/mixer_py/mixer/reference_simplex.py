"""Dense bounded-variable primal simplex in float64, the LP engine of the prioritized
reference (docs/prioritized.md section 3): `A x = b` with `lb <= x <= ub`, a handful of
rows (the table's axes) and of columns (motors, scales, thrust, artificials).

One tableau `B^-1 A`; nonbasic variables sit exactly on a bound; Bland's rule (the
lowest eligible index enters, the lowest basic index leaves on a tie) so it cannot cycle;
one iteration budget for the whole cycle (`Tableau.left`), spent by pivots and bound
flips alike. Each level of the prioritized allocator minimizes one variable and then
moves that variable's bounds, so the point stays feasible and the basis is reused (the
warm start). Written to be mirrored with fixed-size float32 arrays: nothing in the loop
needs more storage than the tableau.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

Vector = NDArray[np.float64]
PIVOT_TOL = 1e-9  # |entry| below this is no pivot
COST_TOL = 1e-9  # reduced costs within this of 0 are optimal
FEASIBILITY_TOL = 1e-9  # phase 1: an artificial sum above this is infeasible


@dataclass
class Tableau:
    """The simplex state: tableau (m x n), basis (m column indices), every variable's
    value x (n), its bounds, and the iterations left in the cycle's budget."""

    t: Vector
    basis: NDArray[np.int64]
    x: Vector
    lb: Vector
    ub: Vector
    left: int
    artificial: int  # columns from here on are phase-1 artificials


def phase_one(a: Vector, b: Vector, lb: Vector, ub: Vector, x: Vector, cap: int) -> Tableau:
    """A basis of artificials for A x = b with the (nonbasic, on-bound) start x: row i
    gets s_i y_i with s_i = sign(b - A x)_i, so y = |b - A x| >= 0 starts basic."""
    m, n = a.shape
    r = b - a @ x
    sign = np.where(r < 0.0, -1.0, 1.0)
    t = np.hstack([a * sign[:, None], np.eye(m)])
    return Tableau(
        t, np.arange(n, n + m), np.concatenate([x, np.abs(r)]),
        np.concatenate([lb, np.zeros(m)]), np.concatenate([ub, np.full(m, np.inf)]), cap, n,
    )  # fmt: skip


def entering(tab: Tableau, reduced: Vector) -> tuple[int, float]:
    """Bland: the lowest-index nonbasic column whose move lowers the cost, and its
    direction (+1 up, -1 down); (-1, 0) when none (optimal)."""
    is_basic = np.zeros(tab.x.size, dtype=bool)
    is_basic[tab.basis] = True
    up = (reduced < -COST_TOL) & (tab.x < tab.ub)
    down = (reduced > COST_TOL) & (tab.x > tab.lb)
    eligible = ~is_basic & (up | down)
    if not eligible.any():
        return -1, 0.0
    q = int(np.argmax(eligible))
    return q, 1.0 if up[q] else -1.0


def ratio_test(tab: Tableau, q: int, direction: float) -> tuple[int, float]:
    """How far x_q can move (its own bound flip, or a basic variable reaching a bound)
    and which row leaves (-1: the bound flip). Ties go to the lowest basic index."""
    alpha = direction * tab.t[:, q]
    xb, lb, ub = tab.x[tab.basis], tab.lb[tab.basis], tab.ub[tab.basis]
    with np.errstate(divide="ignore", invalid="ignore"):
        down = np.where(alpha > PIVOT_TOL, (xb - lb) / alpha, np.inf)
        up = np.where(alpha < -PIVOT_TOL, (ub - xb) / -alpha, np.inf)
    limit = np.maximum(np.minimum(down, up), 0.0)
    flip = tab.ub[q] - tab.lb[q]
    best = float(limit.min()) if limit.size else np.inf
    if flip <= best:
        return -1, float(flip)
    ties = np.flatnonzero(limit <= best + 1e-12)
    return int(ties[np.argmin(tab.basis[ties])]), best


def pivot(tab: Tableau, p: int, q: int) -> None:
    """Column q enters the basis in row p."""
    row = tab.t[p] / tab.t[p, q]
    tab.t -= np.outer(tab.t[:, q], row)
    tab.t[p] = row
    tab.basis[p] = q


def residue_pivot(tab: Tableau, p: int, q: int, alpha: float, delta: float) -> bool:
    """A degenerate step (row p's basic variable moves by alpha delta, ~0) whose pivot is a
    rounding residue of an exact 0 relative to its row (after a pivot on a tiny d_j the
    row's entries reach 1e7, so a residue clears PIVOT_TOL): pivoting there would make
    the basis near-singular. Instead that variable leaves on its row's largest entry
    (x unchanged; outside Bland's rule, the cycle's budget still bounds it) and the next
    iteration picks again. True when done so."""
    row = np.abs(tab.t[p])
    if abs(alpha * delta) > PIVOT_TOL or row[q] >= PIVOT_TOL * row.max():
        return False
    is_basic = np.zeros(row.size, dtype=bool)
    is_basic[tab.basis] = True
    row[is_basic | (tab.lb >= tab.ub)] = 0.0
    e = int(np.argmax(row))
    if row[e] <= row[q]:
        return False
    leaving = tab.basis[p]
    tab.x[leaving] = tab.lb[leaving] if alpha > 0 else tab.ub[leaving]  # where it stops
    pivot(tab, p, e)
    return True


def step(tab: Tableau, q: int, direction: float) -> bool:
    """Move x_q in its direction as far as the bounds allow; False if nothing stops it."""
    p, delta = ratio_test(tab, q, direction)
    if not np.isfinite(delta):
        return False
    alpha = direction * tab.t[:, q]
    if p >= 0 and residue_pivot(tab, p, q, float(alpha[p]), delta):
        return True
    tab.x[tab.basis] -= alpha * delta
    tab.x[q] += direction * delta
    if p < 0:
        tab.x[q] = tab.ub[q] if direction > 0 else tab.lb[q]
        return True
    leaving = tab.basis[p]
    tab.x[leaving] = tab.lb[leaving] if alpha[p] > 0 else tab.ub[leaving]
    pivot(tab, p, q)
    return True


def minimize(tab: Tableau, cost: Vector) -> bool:
    """Minimize cost @ x from the current feasible basis; False when the iteration
    budget ran out first (x is then feasible, not optimal)."""
    while True:
        reduced = cost - cost[tab.basis] @ tab.t
        q, direction = entering(tab, reduced)
        if q < 0:
            return True
        if tab.left <= 0:
            return False
        tab.left -= 1
        if not step(tab, q, direction):
            return False


def drive_out_artificials(tab: Tableau) -> None:
    """After phase 1: every artificial leaves the basis (a degenerate pivot on the
    largest entry of its row) unless its row is empty; then all are fixed at 0."""
    for p in range(tab.basis.size):
        if tab.basis[p] < tab.artificial:
            continue
        row = np.abs(tab.t[p, : tab.artificial])
        q = int(np.argmax(row))
        if row[q] > PIVOT_TOL:
            tab.x[tab.basis[p]] = 0.0
            pivot(tab, p, q)
    tab.lb[tab.artificial :] = 0.0
    tab.ub[tab.artificial :] = 0.0
    tab.x[tab.artificial :] = 0.0


def feasible_start(
    a: Vector, lb: Vector, ub: Vector, x: Vector, cap: int
) -> tuple[Tableau, Literal["feasible", "infeasible", "cap"]]:
    """Phase 1 for A x = 0: a feasible basis without artificials ("feasible"), or the
    verdict that there is none ("infeasible"), or "cap" when the budget ran out first."""
    tab = phase_one(a, np.zeros(a.shape[0]), lb, ub, x, cap)
    cost = np.concatenate([np.zeros(tab.artificial), np.ones(a.shape[0])])
    if not minimize(tab, cost):
        return tab, "cap"
    if float(tab.x[tab.artificial :].sum()) > FEASIBILITY_TOL:
        return tab, "infeasible"
    drive_out_artificials(tab)
    return tab, "feasible"
