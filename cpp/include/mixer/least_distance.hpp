// The prioritized allocator's tie-break (docs/prioritized.md section 1), as the numpy
// reference python/mixer_py/mixer/reference_tiebreak.py: among the outputs that achieve
// a* = E u0, the one nearest P a*. In the null space of E (null_space.hpp: u = p + Z w, p
// = u0 + Z Z^T (P a* - u0)) it is min |w|^2 over lo - p <= Z w <= hi - p, in k = N - rank E
// variables, solved by Goldfarb and Idnani's dual active-set method (Math. Programming 27,
// 1983) with the identity as Hessian: from w = 0 the most violated row is added, a partial
// step drops the active row whose multiplier reaches 0 first; the dual objective rises at
// every step, so degenerate vertices cannot make it cycle. At most k rows are active; one
// Cholesky solve of their Gram matrix per iteration. A failed rotor (lo = hi) is two rows.
// A row dependent on the active ones and violated by rounding only (float32, at a vertex
// of the active rows) counts as met. If the cycle's iteration budget runs out first, the
// feasible u0 is kept. No heap.
#pragma once

#include <cstdint>

#include "mixer/dual_active_set.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/null_space.hpp"
#include "mixer/square_root.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr float kViolationTolerance = 1e-6f;  // row violated by less (over |row|): met
inline constexpr float kDependenceTolerance = 1e-4f;  // |z| below this (over |row|): dependent
inline constexpr float kNoStep = 3.0e38f;             // "infinite" step length
inline constexpr float kRoundingViolation = 1e-5f;    // (over |row| per active row): met

namespace detail {

// The most violated inactive row, or -1 when w meets every row. Rows i and N + i are Z_i
// and -Z_i (least_distance_tiebreak): one product per motor serves both. zero: w = 0 (the
// start), whose products sum to +0 exactly, so none is taken.
template <int N>
int most_violated(const DualActiveSet<N>& q, const float (&w)[N], bool zero = false) {
  int worst = -1;
  float most = -kViolationTolerance;
  for (int i = 0; i < N; ++i) {
    const float norm = q.space->row_norm[i];
    if (!(norm > 0.0f)) continue;
    float zw = 0.0f;
    for (int c = 0; c < q.k && !zero; ++c) zw += q.space->z[c][i] * w[c];
    for (int side = 0; side < 2; ++side) {
      const int r = side == 0 ? i : N + i;
      const float value = (side == 0 ? zw : -zw) - row_bound(q, r);
      if (!row_active(q, r) && value < most * norm) {  // value / norm < most, norm > 0
        most = value / norm;
        worst = r;
      }
    }
  }
  return worst;
}

// Adds row `add`: steps (full or partial, dropping rows) until it is active. False when
// the budget ran out, or no step is possible (no feasible point: rounding).
template <int N>
bool add_row(DualActiveSet<N>& q, int add, float (&w)[N], int& left) {
  const float(&zs)[N][N] = q.space->z;
  const int motor = row_motor<N>(add);
  const float sign = row_sign<N>(add);
  const float norm = q.space->row_norm[motor];
  float multiplier = 0.0f;
  for (;;) {
    if (left <= 0) return false;
    --left;
    float r[N] = {};
    if (!active_solve(q, add, r)) return false;
    float z[N];
    float z_norm = 0.0f, z_n = 0.0f, slack = -row_bound(q, add);
    for (int c = 0; c < q.k; ++c) {
      const float n = sign * zs[c][motor];  // row `add`
      z[c] = n;
      for (int a = 0; a < q.size; ++a) {
        z[c] -= (row_sign<N>(q.active[a]) * zs[c][row_motor<N>(q.active[a])]) * r[a];
      }
      z_norm += z[c] * z[c];
      z_n += z[c] * n;
      slack += n * w[c];
    }
    const bool moves = square_root(z_norm) > kDependenceTolerance * norm && z_n > 0.0f;
    const float full = moves ? -slack / z_n : kNoStep;
    float partial = kNoStep;
    int drop = -1;
    for (int a = 0; a < q.size; ++a) {
      if (r[a] > kViolationTolerance && q.mult[a] / r[a] < partial) {
        partial = q.mult[a] / r[a];
        drop = a;
      }
    }
    const float step = full < partial ? full : partial;
    if (!(step < kNoStep)) {  // no step: the row depends on the active ones
      // violated by rounding only (w a vertex of the active rows): met; it stays out. The
      // rounding of w grows with the active rows it solves (float32, up to k = 12 here)
      const bool met = slack >= -kRoundingViolation * static_cast<float>(q.size) * norm;
      set_active(q, add, met);
      return met;
    }
    for (int a = 0; a < q.size; ++a) q.mult[a] -= step * r[a];
    multiplier += step;
    for (int c = 0; c < q.k && moves; ++c) w[c] += step * z[c];
    if (full <= partial) {
      set_active(q, add, true);
      q.active[q.size] = static_cast<std::int8_t>(add);
      q.mult[q.size++] = multiplier;
      return true;
    }
    set_active(q, q.active[drop], false);
    q.factored = q.factored < drop ? q.factored : drop;  // rows from drop on: new rows
    for (int a = drop; a + 1 < q.size; ++a) {
      q.active[a] = q.active[a + 1];
      q.mult[a] = q.mult[a + 1];
    }
    --q.size;
  }
}

}  // namespace detail

// u: in, the levels' point u0 (inside lo, hi); out, the tie-break's output. target: P a*
// (dim N, normalized thrust). Returns the iterations left (0: the budget ran out, u0 kept).
template <int N>
int least_distance_tiebreak(const NullSpace<N>& space, const float (&target)[N],
                            const float (&lo)[N], const float (&hi)[N], float (&u)[N],
                            int left) {
  if (space.k == 0) return left;
  DualActiveSet<N> q;  // no row is active yet
  q.space = &space;
  q.k = space.k;
  float p[N];
  for (int i = 0; i < N; ++i) p[i] = u[i];
  bool same = true;  // u = P a* already (the closed form's start): p = u
  for (int i = 0; i < N; ++i) same &= target[i] == u[i];
  for (int c = 0; c < q.k && !same; ++c) {
    float dot = 0.0f;
    for (int i = 0; i < N; ++i) dot += space.z[c][i] * (target[i] - u[i]);
    for (int i = 0; i < N; ++i) p[i] += dot * space.z[c][i];
  }
  q.lo = lo;
  q.hi = hi;
  q.p = p;
  float w[N] = {};
  for (int add = detail::most_violated(q, w, true); add >= 0; add = detail::most_violated(q, w)) {
    if (!detail::add_row(q, add, w, left)) return 0;
  }
  for (int i = 0; i < N; ++i) {
    float v = p[i];
    for (int c = 0; c < q.k; ++c) v += space.z[c][i] * w[c];
    u[i] = v > lo[i] ? (v < hi[i] ? v : hi[i]) : lo[i];
  }
  return left > 0 ? left : 1;
}

MIXER_FP_STRICT_END
}  // namespace mixer
