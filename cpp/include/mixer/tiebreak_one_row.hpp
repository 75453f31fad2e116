// The tie-break (least_distance.hpp) by guessing its active limits: from p = P a* (in the
// fiber E u = a*), the limits p violates set exactly, u = p + Z Z_V^T beta with
// (Z Z^T)_VV beta = b_V - p_V, the nearest point of the fiber on them; the limits u still
// violates are added and the projection redone (kGuessRounds in all). If every limit holds
// and every multiplier has its sign (beta <= 0 at an upper limit, >= 0 at a lower one),
// the KKT conditions hold and u is the unique optimum, the one the dual active-set method
// reaches. Else (a row that must leave, more than kGuessRows rows) the caller runs that
// method. Rows are only added, and the rounds are capped: no cycling.
#pragma once

#include "mixer/fp_strict.hpp"
#include "mixer/least_distance.hpp"
#include "mixer/null_space.hpp"
#include "mixer/small_solve.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr int kGuessRows = 4;
inline constexpr int kGuessRounds = 3;  // guesses: the violated rows, then those still violated

// p: P a* (dim N), in the fiber; lo, hi: the limits. u: the answer when true (else
// untouched; u may be p).
template <int N>
bool tiebreak_one_row(const NullSpace<N>& space, const float (&p)[N], const float (&lo)[N],
                      const float (&hi)[N], float (&u)[N]) {
  int rows[kGuessRows], r = 0;
  float bound[kGuessRows];
  float x[N];
  for (int i = 0; i < N; ++i) x[i] = p[i];
  for (int round = 0; round < kGuessRounds; ++round) {
    const int before = r;
    for (int i = 0; i < N; ++i) {  // violated beyond the QP's own tolerance, at x
      const float slack = kViolationTolerance * space.row_norm[i];
      const bool below = x[i] < lo[i] - slack, above = x[i] > hi[i] + slack;
      if (!(below || above)) continue;
      if (r == kGuessRows || r == space.k) return false;
      rows[r] = i, bound[r++] = below ? lo[i] : hi[i];
    }
    if (r == before) break;  // x meets every limit
    float m[kGuessRows][kGuessRows], rhs[kGuessRows], beta[kGuessRows];
    for (int a = 0; a < r; ++a) {
      for (int b = 0; b < r; ++b) m[a][b] = space.projector[rows[a]][rows[b]];
      rhs[a] = bound[a] - p[rows[a]];
    }
    if (!detail::solve_small(m, rhs, r, beta)) return false;
    for (int i = 0; i < N; ++i) x[i] = p[i];
    for (int a = 0; a < r; ++a) {
      const bool upper = bound[a] == hi[rows[a]] && bound[a] != lo[rows[a]];
      if (upper ? beta[a] > 0.0f : beta[a] < 0.0f) return false;  // that row would leave
      for (int i = 0; i < N; ++i) x[i] += beta[a] * space.projector[rows[a]][i];
    }
    if (round + 1 == kGuessRounds) {
      for (int i = 0; i < N; ++i) {
        const float slack = kViolationTolerance * space.row_norm[i];
        if (!(x[i] >= lo[i] - slack && x[i] <= hi[i] + slack)) return false;
      }
    }
  }
  if (r == 0) return false;
  for (int i = 0; i < N; ++i) u[i] = x[i] > lo[i] ? (x[i] < hi[i] ? x[i] : hi[i]) : lo[i];
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
