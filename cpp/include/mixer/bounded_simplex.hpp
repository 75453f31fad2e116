// Dense bounded-variable primal simplex, float32 and fixed size: the LP engine of the
// prioritized allocator (docs/prioritized.md section 3), the same method as the numpy
// reference python/mixer_py/mixer/reference_simplex.py. A x = b with lb <= x <= ub; a
// tableau B^-1 A of at most R rows (the table's axes) and C columns (motors, scales,
// thrust, phase-1 artificials). Nonbasic variables sit exactly on a bound; Dantzig's rule,
// then after a degenerate step Bland's (the lowest eligible column enters, the lowest basic
// index leaves on a tie), which cannot cycle; one iteration budget per cycle (`left`),
// spent by pivots and bound flips alike. No heap, no exceptions, loops bounded by R and C.
#pragma once

#include <cstdint>

#include "mixer/fp_strict.hpp"
#include "mixer/tables.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr float kPivotTolerance = 1e-4f;       // |entry| below this is no pivot
inline constexpr float kFixedPivotTolerance = 1e-6f;  // the same in a fixed variable's row
inline constexpr float kBoundSlack = 1e-6f;           // Harris: bounds relaxed by this
inline constexpr float kCostTolerance = 1e-6f;        // |reduced cost| below this is optimal
inline constexpr float kFeasibilityTolerance = 1e-5f;  // phase 1: artificial sum above: none
inline constexpr float kUnbounded = 1e30f;            // upper bound of an artificial

template <int R, int C>
struct Simplex {
  static_assert(R >= 1 && R <= kMaxAxes && C > R, "tableau of at most 6 rows");
  float t[R][C];        // B^-1 A
  // A itself, for simplex_refactor: not stored (R x C floats of stack) but rebuilt from
  // what the LP was loaded from (simplex_a): row i is sign[i] (as phase 1 set it) times the
  // table's e[0..motors)[e_column[i]], then value[i] in column at[i] and 0 in the others
  // before `artificial`; then the artificials' identity.
  const float (*e)[R] = nullptr;
  std::int8_t e_column[R], at[R];
  float value[R], sign[R];
  int motors = 0;
  float x[C];           // every variable's value
  float lb[C];          // bounds (a fixed variable has lb == ub)
  float ub[C];
  std::int8_t basis[R];  // column basic in each row
  bool basic[C];
  int rows = 0;          // rows in use
  int cols = 0;          // columns in use; artificials are the last `rows`
  int artificial = 0;    // first artificial column
  int left = 0;          // iterations left in the cycle's budget
  bool pivoted = false;  // a pivot since the last simplex_refactor
};

// Column q enters the basis in row p.
template <int R, int C>
void simplex_pivot(Simplex<R, C>& s, int p, int q) {
  const float inverse = 1.0f / s.t[p][q];
  for (int j = 0; j < s.cols; ++j) {
    s.t[p][j] *= inverse;
  }
  s.t[p][q] = 1.0f;
  for (int i = 0; i < s.rows; ++i) {
    const float factor = s.t[i][q];
    if (i == p || factor == 0.0f) {
      continue;
    }
    for (int j = 0; j < s.cols; ++j) {
      s.t[i][j] -= factor * s.t[p][j];
    }
    s.t[i][q] = 0.0f;
  }
  s.basic[s.basis[p]] = false;
  s.basic[q] = true;
  s.basis[p] = static_cast<std::int8_t>(q);
  s.pivoted = true;
}

// The nonbasic column whose move lowers cost @ x: Dantzig's (the largest |reduced cost|),
// or with `bland` the lowest such column; direction +1 (up) or -1 (down). -1 when there is
// none (optimal). cost: dim C.
template <int R, int C>
int simplex_entering(const Simplex<R, C>& s, const float (&cost)[C], bool bland,
                     float& direction) {
  int costly[R];  // the rows whose basic variable has a cost (one, for a level)
  int count = 0;
  for (int i = 0; i < s.rows && i < R; ++i) {
    if (cost[s.basis[i]] != 0.0f) costly[count++] = i;
  }
  int entering = -1;
  float largest = 0.0f;
  for (int j = 0; j < s.cols; ++j) {
    if (s.basic[j] || !(s.lb[j] < s.ub[j])) {
      continue;
    }
    float reduced = cost[j];
    for (int k = 0; k < count; ++k) {
      reduced -= cost[s.basis[costly[k]]] * s.t[costly[k]][j];
    }
    const bool up = reduced < -kCostTolerance && s.x[j] < s.ub[j];
    const bool down = reduced > kCostTolerance && s.x[j] > s.lb[j];
    const float gain = reduced < 0.0f ? -reduced : reduced;
    if ((up || down) && gain > largest) {
      largest = gain;
      entering = j;
      direction = up ? 1.0f : -1.0f;
      if (bland) return j;
    }
  }
  return entering;
}

// The smallest pivot in the row of basic variable b: kPivotTolerance, or for a fixed
// variable (a level's optimum) kFixedPivotTolerance, so that no step moves it past its
// value by more than that times the step.
template <int R, int C>
float pivot_tolerance(const Simplex<R, C>& s, int b) {
  return s.lb[b] < s.ub[b] ? kPivotTolerance : kFixedPivotTolerance;
}

// Moves x_q in `direction` as far as the bounds allow: its own bound flip, or a basic
// variable reaching a bound, which leaves. Harris' two passes, against float32 rounding:
// the longest step with every bound relaxed by kBoundSlack, then among the rows that stop
// within it the largest pivot (ties: the lowest basic index), so that no pivot is a
// rounding residue.
template <int R, int C>
float simplex_step(Simplex<R, C>& s, int q, float direction) {
  float relaxed = s.ub[q] - s.lb[q];
  for (int i = 0; i < s.rows; ++i) {
    const float alpha = direction * s.t[i][q];
    const int b = s.basis[i];
    const float tolerance = pivot_tolerance(s, b);
    float limit = relaxed;
    if (alpha > tolerance) {
      limit = (s.x[b] - s.lb[b] + kBoundSlack) / alpha;
    } else if (alpha < -tolerance) {
      limit = (s.ub[b] - s.x[b] + kBoundSlack) / -alpha;
    }
    limit = limit > 0.0f ? limit : 0.0f;  // a basic variable already past its bound: no move
    relaxed = limit < relaxed ? limit : relaxed;
  }
  int p = -1;
  float best = s.ub[q] - s.lb[q];
  float size = 0.0f;
  for (int i = 0; i < s.rows; ++i) {
    const float alpha = direction * s.t[i][q];
    const float magnitude = alpha < 0.0f ? -alpha : alpha;
    const int b = s.basis[i];
    if (!(magnitude > pivot_tolerance(s, b))) continue;
    float limit = alpha > 0.0f ? (s.x[b] - s.lb[b]) / alpha : (s.ub[b] - s.x[b]) / -alpha;
    limit = limit > 0.0f ? limit : 0.0f;
    const bool better = magnitude > size || (magnitude == size && b < s.basis[p]);
    if (limit <= relaxed && limit < s.ub[q] - s.lb[q] && better) {
      p = i;
      best = limit;
      size = magnitude;
    }
  }
  if (p >= 0 && size < kPivotTolerance) {  // only a fixed variable's row: a float32 residue
    float largest = kPivotTolerance;         // (0 exactly) would give a near-singular basis,
    int e = -1;                              // so the fixed variable leaves on its row's
    for (int j = 0; j < s.cols; ++j) {       // largest entry instead (x unchanged): step 0
      const float v = s.t[p][j] < 0.0f ? -s.t[p][j] : s.t[p][j];
      if (!s.basic[j] && s.lb[j] < s.ub[j] && v > largest) largest = v, e = j;
    }
    if (e >= 0) { simplex_pivot(s, p, e); return 0.0f; }
  }
  for (int i = 0; i < s.rows; ++i) {
    s.x[s.basis[i]] -= direction * s.t[i][q] * best;
  }
  if (p < 0) {
    s.x[q] = direction > 0.0f ? s.ub[q] : s.lb[q];
    return best;
  }
  s.x[q] += direction * best;
  const int leaving = s.basis[p];
  s.x[leaving] = direction * s.t[p][q] > 0.0f ? s.lb[leaving] : s.ub[leaving];
  simplex_pivot(s, p, q);
  return best;
}

// Minimizes cost @ x from the current feasible basis; false when the budget ran out first
// (x is then feasible, not optimal). Dantzig's rule until the first degenerate step, then
// Bland's, which cannot cycle: so the loop ends (before the budget, but for rounding).
template <int R, int C>
bool simplex_minimize(Simplex<R, C>& s, const float (&cost)[C]) {
  bool bland = false;
  for (;;) {
    float direction = 0.0f;
    const int q = simplex_entering(s, cost, bland, direction);
    if (q < 0) {
      return true;
    }
    if (s.left <= 0) {
      return false;
    }
    --s.left;
    bland |= !(simplex_step(s, q, direction) > 0.0f);
  }
}

MIXER_FP_STRICT_END
}  // namespace mixer
