// The tie-break's answer without its iterations when a* lies on the boundary of Z
// (prioritized_facets.hpp, docs/prioritized.md section 3): a slab of zonotope.hpp that a*
// touches, n.a* = upper (or lower), holds every motor with n.E_i > 0 at hi and < 0 at lo
// (or the reverse), as only then does the sum reach its bound. The motors left (those in
// the slab's face, at most 3 and independent) follow from E u = a*: one output achieves
// a*, so it is the tie-break's. Anything less clear (no touching slab, a motor in
// between, 4 free motors, a residual) is left to least_distance.hpp.
#pragma once

#include "mixer/facet_inside.hpp"
#include "mixer/facet_ray.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/small_solve.hpp"
#include "mixer/zonotope.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr float kFiberResidual = 1e-5f;  // |E u - a*| allowed, and u past its limits
inline constexpr int kMaxTouched = 8;            // touched slabs read (more: a vertex; the QP)

namespace detail {

// The slabs of E alone that a touches (at most kMaxTouched, else -1): slab[t], and top[t]
// when at the upper bound. A flat slab (lower = upper: the padding, or a failed face)
// holds nothing and is skipped.
template <int N>
int touched_slabs(const ZonotopeFacets<N>& z, const float* lower, const float* upper,
                  const float (&a)[4], int (&slab)[kMaxTouched], bool (&top)[kMaxTouched]) {
  int count = 0;
  for (int k = z.begin[1]; k < z.begin[2]; k += 4) {
    int mask_top = 0, mask_bottom = 0;
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
    const __m128 n[4] = {_mm_load_ps(&z.n[0][k]), _mm_load_ps(&z.n[1][k]),
                         _mm_load_ps(&z.n[2][k]), _mm_load_ps(&z.n[3][k])};
    const __m128 na = dot4<15u>(n, a), tol = _mm_set1_ps(kTouching);
    mask_top = _mm_movemask_ps(_mm_cmple_ps(_mm_sub_ps(_mm_loadu_ps(upper + k), na), tol));
    mask_bottom = _mm_movemask_ps(_mm_cmple_ps(_mm_sub_ps(na, _mm_loadu_ps(lower + k)), tol));
#else
    for (int q = 0; q < 4; ++q) {
      const float n[4] = {z.n[0][k + q], z.n[1][k + q], z.n[2][k + q], z.n[3][k + q]};
      const float na = dot1<15u>(n, a);
      mask_top |= (upper[k + q] - na <= kTouching) << q;
      mask_bottom |= (na - lower[k + q] <= kTouching) << q;
    }
#endif
    // one bound touched, not both (a flat slab); lanes in order, lowest first
    for (int one = mask_top ^ mask_bottom; one != 0; one &= one - 1) {
      if (count == kMaxTouched) return -1;
      const int q = __builtin_ctz(static_cast<unsigned>(one));
      slab[count] = k + q, top[count++] = ((mask_top >> q) & 1) != 0;
    }
  }
  return count;
}

// y: the outputs of the n free motors use[0..n) with sum_p g[use[p]] y_p = rest, by their
// normal equations (n known to the compiler: unrolled); false if singular or the residual
// is above kFiberResidual.
template <int n>
MIXER_INLINE bool normal_solve(const float (&g)[4][4], const int (&use)[3], const float (&rest)[4],
                               float (&y)[3]) {
  float gu[3][4] = {};
#pragma GCC unroll 3
  for (int p = 0; p < n; ++p)
    for (int j = 0; j < 4; ++j) gu[p][j] = g[use[p]][j];
  float m[3][3] = {}, b[3] = {};
#pragma GCC unroll 3
  for (int p = 0; p < n; ++p) {
    const float(&gp)[4] = gu[p];
#pragma GCC unroll 3
    for (int q = p; q < n; ++q) {  // symmetric: the same products, summed in the same order
      const float(&gq)[4] = gu[q];
      m[p][q] = m[q][p] = ((gp[0] * gq[0] + gp[1] * gq[1]) + gp[2] * gq[2]) + gp[3] * gq[3];
    }
    b[p] = ((gp[0] * rest[0] + gp[1] * rest[1]) + gp[2] * rest[2]) + gp[3] * rest[3];
  }
  if (!solve_rows<n>(m, b, y)) return false;
  bool met = true;
  for (int j = 0; j < 4; ++j) {
    float e = -rest[j];
#pragma GCC unroll 3
    for (int p = 0; p < n; ++p) e += gu[p][j] * y[p];
    met &= e <= kFiberResidual && e >= -kFiberResidual;
  }
  return met;
}

// x (dim r <= 4): free motors' outputs with sum_p g[p] x_p = rest (g: their generators), by
// the normal equations of 3 of them (for r = 4 one held at 0: a point of the line); false
// if none solve.
inline bool free_motors(const float (&g)[4][4], int r, const float (&rest)[4], float (&x)[4]) {
  for (int drop = r == 4 ? 0 : -1; drop < (r == 4 ? 4 : 0); ++drop) {
    int use[3] = {}, n = 0;
    for (int p = 0; p < r; ++p)
      if (p != drop) use[n++] = p;
    float y[3] = {};
    const bool met = n == 3   ? normal_solve<3>(g, use, rest, y)
                     : n == 2 ? normal_solve<2>(g, use, rest, y)
                     : n == 1 ? normal_solve<1>(g, use, rest, y)
                              : normal_solve<0>(g, use, rest, y);
    if (!met) continue;
    for (int p = 0; p < 4; ++p) x[p] = 0.0f;
    for (int p = 0; p < n; ++p) x[use[p]] = y[p];
    return true;
  }
  return false;
}

// x: in, a point of the line of 4 free motors; out, its point nearest target in limits.
// g: the free motors' generators.
template <int N>
bool nearest_on_line(const float (&g)[4][4], const int (&free)[4], const float (&target)[N],
                     const float (&lo)[N], const float (&hi)[N], float (&x)[4]) {
  float rows[4][4], w[4];  // E restricted to the free motors, by axis; w: its null vector
  for (int j = 0; j < 4; ++j)
    for (int p = 0; p < 4; ++p) rows[j][p] = g[p][j];
  bool found = false;
  for (int skip = 3; skip >= 0 && !found; --skip) {
    const int a = skip == 0 ? 1 : 0, b = skip <= 1 ? 2 : 1, c = skip <= 2 ? 3 : 2;
    found = normal_to(rows[a], rows[b], rows[c], w);
  }
  if (!found) return false;
  float tau = 0.0f, t_lo = -3.0e38f, t_hi = 3.0e38f;  // x + tau w, |w| = 1
  for (int p = 0; p < 4; ++p) {
    tau += w[p] * (target[free[p]] - x[p]);
    if (!(w[p] > kInFace || w[p] < -kInFace)) continue;
    const float e = (lo[free[p]] - x[p]) / w[p], f = (hi[free[p]] - x[p]) / w[p];
    t_lo = (e < f ? e : f) > t_lo ? (e < f ? e : f) : t_lo;
    t_hi = (e < f ? f : e) < t_hi ? (e < f ? f : e) : t_hi;
  }
  if (!(t_lo <= t_hi)) return false;
  tau = tau > t_lo ? (tau < t_hi ? tau : t_hi) : t_lo;
  for (int p = 0; p < 4; ++p) x[p] += tau * w[p];
  return true;
}

}  // namespace detail

// u: the tie-break's output for a (by the axes roll, pitch, yaw, thrust) when the touched
// slabs leave at most 4 motors free: 3 are fixed by E u = a, and 4 (a face with four
// motors in one 3-space: symmetric frames) span a line, on which the nearest point to
// target (P a*) within the limits is the answer. False (u untouched, u may be target)
// otherwise. lower, upper: the slabs' bounds.
template <int N>
bool facet_fiber(const ZonotopeFacets<N>& z, const float* lower, const float* upper,
                 const float (&a)[4], const float (&target)[N], const float (&lo)[N],
                 const float (&hi)[N], float (&u)[N]) {
  static_assert(N <= 16, "motor bits in std::uint16_t");
  const unsigned stopped = detail::equal_motors(lo, hi);  // held there, whatever a slab says
  int slab[kMaxTouched];
  bool top[kMaxTouched];
  const int touched = detail::touched_slabs(z, lower, upper, a, slab, top);
  if (touched <= 0) return false;  // none (a* inside Z), or more than kMaxTouched
  const unsigned live = ~stopped;
  unsigned at_hi = 0u, at_lo = 0u;  // held by the touched slabs (zonotope.hpp's motor bits)
  for (int t = 0; t < touched; ++t) {
    const int k = slab[t];
    if ((z.unclear[k] & live) != 0u) return false;  // a motor neither in the face nor off it
    const unsigned up = (top[t] ? z.pos[k] : z.neg[k]) & live;
    const unsigned down = (top[t] ? z.neg[k] : z.pos[k]) & live;
    if (((up & at_lo) | (down & at_hi)) != 0u) return false;  // two slabs disagree: not this a*
    at_hi |= up, at_lo |= down;
  }
  constexpr unsigned all = N == 16 ? 0xffffu : (1u << N) - 1u;
  const unsigned held = (stopped | at_hi | at_lo) & all;
  const unsigned loose = all & ~held;
  float rest[4] = {a[0], a[1], a[2], a[3]};  // a* less what the held motors make, in order
  for (unsigned bits = held; bits != 0u; bits &= bits - 1u) {
    const int i = __builtin_ctz(bits);
    const float v = ((at_hi >> i) & 1u) != 0u ? hi[i] : lo[i];
    for (int j = 0; j < 4; ++j) rest[j] -= z.g[i][j] * v;
  }
  int free[4] = {};
  float g[4][4] = {};  // the free motors' generators, gathered
  int r = 0;
  for (unsigned bits = loose; bits != 0u; bits &= bits - 1u, ++r) {
    if (r == 4) return false;  // more than 4 free motors
    free[r] = __builtin_ctz(bits);
    for (int j = 0; j < 4; ++j) g[r][j] = z.g[free[r]][j];
  }
  float x[4] = {};
  if (!detail::free_motors(g, r, rest, x)) return false;
  if (r == 4 && !detail::nearest_on_line(g, free, target, lo, hi, x)) return false;
  for (int q = 0; q < r; ++q) {
    const int i = free[q];
    if (!(x[q] >= lo[i] - kFiberResidual && x[q] <= hi[i] + kFiberResidual)) return false;
  }
  for (int i = 0; i < N; ++i) u[i] = lo[i];
  for (unsigned bits = at_hi; bits != 0u; bits &= bits - 1u) {
    const int i = __builtin_ctz(bits);
    u[i] = hi[i];
  }
  for (int q = 0; q < r; ++q) u[free[q]] = x[q];
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
