// Phase 1 of the bounded simplex (bounded_simplex.hpp) for A x = 0: a feasible basis
// without artificials, or the verdict that there is none, as the numpy reference's
// feasible_start (python/mixer_py/mixer/reference_simplex.py). Row i of A gets an
// artificial s_i y_i with s_i = sign(-A x0)_i, so y = |A x0| >= 0 starts basic; phase 1
// minimizes the sum of the y; then every artificial leaves the basis (a degenerate pivot on
// the largest entry of its row) unless its row is empty, and all are fixed at 0.
#pragma once

#include "mixer/bounded_simplex.hpp"
#include "mixer/fp_strict.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

enum class SimplexStart : std::uint8_t { Feasible = 0, Infeasible = 1, Capped = 2 };

// s holds A (s.rows x n in s.t), the bounds lb, ub and the start x (on bounds) of the n
// structural columns; s.left is the budget. Adds the artificials and runs phase 1.
template <int R, int C>
SimplexStart simplex_start(Simplex<R, C>& s, int n) {
  s.artificial = n;
  s.cols = n + s.rows;
  for (int j = 0; j < s.cols; ++j) {
    s.basic[j] = j >= n;
  }
  for (int i = 0; i < s.rows; ++i) {
    float r = 0.0f;
    for (int j = 0; j < n; ++j) {
      r -= s.t[i][j] * s.x[j];
    }
    const float sign = r < 0.0f ? -1.0f : 1.0f;
    for (int j = 0; j < n; ++j) {
      s.t[i][j] *= sign;
    }
    for (int k = 0; k < s.rows; ++k) {
      s.t[i][n + k] = k == i ? 1.0f : 0.0f;
    }
    s.sign[i] = sign;  // A's row (simplex_a)
    s.basis[i] = static_cast<std::int8_t>(n + i);
    s.x[n + i] = r * sign;
    s.lb[n + i] = 0.0f;
    s.ub[n + i] = kUnbounded;
  }
  float cost[C] = {};
  for (int j = n; j < s.cols; ++j) {
    cost[j] = 1.0f;
  }
  if (!simplex_minimize(s, cost)) {
    return SimplexStart::Capped;
  }
  float infeasibility = 0.0f;
  for (int j = n; j < s.cols; ++j) {
    infeasibility += s.x[j];
  }
  if (infeasibility > kFeasibilityTolerance) {
    return SimplexStart::Infeasible;
  }
  for (int p = 0; p < s.rows; ++p) {
    if (s.basis[p] < n) {
      continue;
    }
    int q = -1;
    float largest = kPivotTolerance;
    for (int j = 0; j < n; ++j) {
      const float entry = s.t[p][j] < 0.0f ? -s.t[p][j] : s.t[p][j];
      if (entry > largest) {
        largest = entry;
        q = j;
      }
    }
    if (q >= 0) {
      s.x[s.basis[p]] = 0.0f;
      simplex_pivot(s, p, q);
    }
  }
  bool kept = false;  // an artificial left basic (its row empty): the columns stay
  for (int j = 0; j < C; ++j) {  // over all C: GCC -O3 bounds n..s.cols wrongly (-Warray-bounds)
    if (j < n || j >= s.cols) continue;
    s.x[j] = s.lb[j] = s.ub[j] = 0.0f;
    kept |= s.basic[j];
  }
  s.cols = kept ? s.cols : n;  // fixed at 0 and nonbasic: no longer pivoted
  return SimplexStart::Feasible;
}

MIXER_FP_STRICT_END
}  // namespace mixer
