// The tie-break (least_distance.hpp) by guessing its active limits: from p = P a* (in the
// fiber E u = a*), the limits p violates set exactly, u = p + Z Z_V^T beta with
// (Z Z^T)_VV beta = b_V - p_V, the nearest point of the fiber on them; the limits u still
// violates are added and the projection redone (kGuessRounds in all). If every limit holds
// and every multiplier has its sign (beta <= 0 at an upper limit, >= 0 at a lower one),
// the KKT conditions hold and u is the unique optimum, the one the dual active-set method
// reaches. Else (a row that must leave, more than kGuessRows rows) the caller runs that
// method. Rows are only added, and the rounds are capped: no cycling.
#pragma once

#include "mixer/facet_inside.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/least_distance.hpp"
#include "mixer/null_space.hpp"
#include "mixer/small_solve.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr int kGuessRows = 4;
inline constexpr int kGuessRounds = 3;  // guesses: the violated rows, then those still violated

namespace detail {

// The limits widened by the QP's own tolerance: low = lo - kViolationTolerance |Z_i|, high
// = hi + it. With SSE2 two arrays, 4 at a time; portable, each made where it is read (no
// 2 N floats on a Cortex-M's stack; the same values).
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
template <int N>
struct WidenedLimits {
  alignas(16) float low[N], high[N];
  WidenedLimits(const NullSpace<N>& space, const float (&lo)[N], const float (&hi)[N]) {
    constexpr int N4 = N / 4 * 4;  // a multiple of 4, then the rest: 4-wide at -O2
    for (int i = 0; i < N4; ++i) {
      const float slack = kViolationTolerance * space.row_norm[i];
      low[i] = lo[i] - slack, high[i] = hi[i] + slack;
    }
    for (int i = N4; i < N; ++i) {
      const float slack = kViolationTolerance * space.row_norm[i];
      low[i] = lo[i] - slack, high[i] = hi[i] + slack;
    }
  }
  MIXER_INLINE float low_of(int i) const { return low[i]; }
  MIXER_INLINE float high_of(int i) const { return high[i]; }
};
#else
template <int N>
struct WidenedLimits {
  const NullSpace<N>& space;
  const float (&lo)[N];
  const float (&hi)[N];
  MIXER_INLINE float low_of(int i) const { return lo[i] - kViolationTolerance * space.row_norm[i]; }
  MIXER_INLINE float high_of(int i) const {
    return hi[i] + kViolationTolerance * space.row_norm[i];
  }
};
#endif

// Bits i of the motors with x_i < low_i (below) or x_i > high_i (either), dim N <= 16: the
// limits a guess adds, in motor order; 4 at a time where SSE2 is (the same comparisons).
template <int N>
MIXER_INLINE unsigned violated_motors(const float (&x)[N], const WidenedLimits<N>& limits,
                                      unsigned& below) {
  unsigned under = 0u, over = 0u;
  int i = 0;
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  for (; i + 4 <= N; i += 4) {
    const __m128 v = _mm_loadu_ps(x + i);
    under |= static_cast<unsigned>(_mm_movemask_ps(_mm_cmplt_ps(v, _mm_loadu_ps(limits.low + i))))
             << i;
    over |= static_cast<unsigned>(_mm_movemask_ps(_mm_cmpgt_ps(v, _mm_loadu_ps(limits.high + i))))
            << i;
  }
#endif
  for (; i < N; ++i) {  // a motor past its limit is rare: one branch per limit for the rest
    const float low = limits.low_of(i), high = limits.high_of(i);
    if (!(x[i] < low) && !(x[i] > high)) continue;
    under |= static_cast<unsigned>(x[i] < low) << i;
    over |= static_cast<unsigned>(x[i] > high) << i;
  }
  below = under;
  return under | over;
}

// u = P a (mix: P by the axes roll, pitch, yaw, thrust, as a); true when inside lo, hi. kWhole:
// u is read when false too (else, where no SIMD runs, the first motor outside ends it).
template <bool kWhole, int N>
bool mix_inside(const float (&mix)[4][N], const float (&lo)[N], const float (&hi)[N],
                const float (&a)[4], float (&u)[N]) {
  const float a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3];
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  constexpr int N4 = N / 4 * 4;  // a local v (no alias with the tables) and loops over a
  alignas(16) float v[N];        // multiple of 4, then the rest: the first are 4-wide
  for (int i = 0; i < N4; ++i)
    v[i] = mix[0][i] * a0 + mix[1][i] * a1 + mix[2][i] * a2 + mix[3][i] * a3;
  for (int i = N4; i < N; ++i)
    v[i] = mix[0][i] * a0 + mix[1][i] * a1 + mix[2][i] * a2 + mix[3][i] * a3;
  for (int i = 0; i < N; ++i) u[i] = v[i];
  return detail::outside_motors<N>(v, lo, hi) == 0u;
#else
  // one motor at a time, into u itself (no copy): outside_motors' test, stopped at the first
  bool inside = true;
  for (int i = 0; i < N; ++i) {
    const float v = mix[0][i] * a0 + mix[1][i] * a1 + mix[2][i] * a2 + mix[3][i] * a3;
    u[i] = v;
    if (!(v >= lo[i]) || !(v <= hi[i])) {
      if constexpr (!kWhole) return false;
      inside = false;
    }
  }
  return inside;
#endif
}

}  // namespace detail

// p: P a* (dim N), in the fiber; lo, hi: the limits. u: the answer when true (else
// untouched; u may be p).
template <int N>
bool tiebreak_one_row(const NullSpace<N>& space, const float (&p)[N], const float (&lo)[N],
                      const float (&hi)[N], float (&u)[N]) {
  static_assert(N <= 16, "motor bits in one unsigned");
  constexpr int N4 = N / 4 * 4;  // loops over a multiple of 4, then the rest: 4-wide at -O2
  const detail::WidenedLimits<N> limits{space, lo, hi};
  int rows[kGuessRows], r = 0;
  float bound[kGuessRows];
  alignas(16) float x[N];
  for (int i = 0; i < N; ++i) x[i] = p[i];
  for (int round = 0; round < kGuessRounds; ++round) {
    unsigned below = 0u;
    unsigned violated = detail::violated_motors(x, limits, below);
    if (violated == 0u) break;  // x meets every limit
    for (; violated != 0u; violated &= violated - 1u) {  // in motor order, as a scan would
      const int i = __builtin_ctz(violated);
      if (r == kGuessRows || r == space.k) return false;
      rows[r] = i, bound[r++] = ((below >> i) & 1u) != 0u ? lo[i] : hi[i];
    }
    float m[kGuessRows][kGuessRows], rhs[kGuessRows], beta[kGuessRows];
    for (int a = 0; a < r; ++a) {
      for (int b = 0; b < r; ++b) m[a][b] = space.projector[rows[a]][rows[b]];
      rhs[a] = bound[a] - p[rows[a]];
    }
    // unrolled up to r = 3 (solve_small's operations in its order: the same beta); 4 rows,
    // the rarest guess, by the loop
    const bool solved = r == 1   ? detail::solve_rows<1>(m, rhs, beta)
                        : r == 2 ? detail::solve_rows<2>(m, rhs, beta)
                        : r == 3 ? detail::solve_rows<3>(m, rhs, beta)
                                 : detail::solve_small(m, rhs, r, beta);
    if (!solved) return false;
    for (int a = 0; a < r; ++a) {
      const bool upper = bound[a] == hi[rows[a]] && bound[a] != lo[rows[a]];
      if (upper ? beta[a] > 0.0f : beta[a] < 0.0f) return false;  // that row would leave
    }
    for (int i = 0; i < N; ++i) x[i] = p[i];
    for (int a = 0; a < r; ++a) {
      const float(&row)[N] = space.projector[rows[a]];
      const float b = beta[a];
      for (int i = 0; i < N4; ++i) x[i] += b * row[i];
      for (int i = N4; i < N; ++i) x[i] += b * row[i];
    }
    for (int i = 0; i < N && round + 1 == kGuessRounds; ++i) {
      if (!(x[i] >= limits.low_of(i) && x[i] <= limits.high_of(i))) return false;  // (NaN too)
    }
  }
  if (r == 0) return false;
  detail::clamp_motors(x, lo, hi, u);
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
