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
#include "mixer/zonotope_bounds.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr float kFiberResidual = 1e-5f;  // |E u - a*| allowed, and u past its limits
inline constexpr int kMaxTouched = 8;            // touched slabs read (more: a vertex; the QP)

namespace detail {

// The slabs of E alone that a touches (at most kMaxTouched, else -1): slab[t], and top[t]
// when at the upper bound. A flat slab (lower = upper: the padding, or a failed face)
// holds nothing and is skipped.
template <int N>
int touched_slabs(const ZonotopeFacets<N>& z, const SlabBounds bounds, const float (&a)[4],
                  int (&slab)[kMaxTouched], bool (&top)[kMaxTouched]) {
  int count = 0;
  for (int k = z.begin[1]; k < z.begin[2]; k += 4) {
    int mask_top = 0, mask_bottom = 0;
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
    const __m128 n[4] = {_mm_load_ps(&z.n[0][k]), _mm_load_ps(&z.n[1][k]),
                         _mm_load_ps(&z.n[2][k]), _mm_load_ps(&z.n[3][k])};
    const __m128 na = dot4<15u>(n, a), tol = _mm_set1_ps(kTouching);
    mask_top = _mm_movemask_ps(_mm_cmple_ps(_mm_sub_ps(bounds.high4(k), na), tol));
    mask_bottom = _mm_movemask_ps(_mm_cmple_ps(_mm_sub_ps(na, bounds.low4(k)), tol));
#else
    // a slab a* touches is rare: one branch per bound (a vcmp, vmrs, branch on Thumb-2)
    // skips the bits of the others
#pragma GCC unroll 4
    for (int q = 0; q < 4; ++q) {
      const float n[4] = {z.n[0][k + q], z.n[1][k + q], z.n[2][k + q], z.n[3][k + q]};
      const float na = dot1<15u>(n, a);
      const float to_top = bounds.high(k + q) - na, to_bottom = na - bounds.low(k + q);
      if (__builtin_expect(to_top <= kTouching || to_bottom <= kTouching, 0)) {
        mask_top |= (to_top <= kTouching) << q;
        mask_bottom |= (to_bottom <= kTouching) << q;
      }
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

// x (dim r <= 4): free motors' outputs with sum_p g[p] x_p = rest (g: their generators), by
// the normal equations of 3 of them (for r = 4 the first that solve, one held at 0: a point
// of the line); false if none solve.
inline bool free_motors(const float* const (&g)[4], int r, const float (&rest)[4],
                        float (&x)[4]) {
  float y[3] = {};
  for (int p = 0; p < 4; ++p) x[p] = 0.0f;
  if (r < 3) {
    const bool met = r == 2   ? normal_solve<2>(g, rest, kFiberResidual, y)
                     : r == 1 ? normal_solve<1>(g, rest, kFiberResidual, y)
                              : normal_solve<0>(g, rest, kFiberResidual, y);
    for (int p = 0; p < r; ++p) x[p] = y[p];
    return met;
  }
  // r = 3: motors 0, 1, 2 (drop 3, which is not there); r = 4: each left out in turn
  for (int drop = r == 4 ? 0 : 3; drop < 4; ++drop) {
    const int a = drop == 0 ? 1 : 0, b = drop <= 1 ? 2 : 1, c = drop <= 2 ? 3 : 2;
    const float* const use[4] = {g[a], g[b], g[c], g[c]};
    if (!normal_solve<3>(use, rest, kFiberResidual, y)) continue;
    x[a] = y[0], x[b] = y[1], x[c] = y[2];
    return true;
  }
  return false;
}

// x: in, a point of the line of 4 free motors; out, its point nearest target in limits.
// g: the free motors' generators.
template <int N>
bool nearest_on_line(const float* const (&g)[4], const int (&free)[4], const float (&target)[N],
                     const float (&lo)[N], const float (&hi)[N], float (&x)[4]) {
  float rows[4][4], w[4];  // E restricted to the free motors, by axis; w: its null vector
#pragma GCC unroll 4
  for (int j = 0; j < 4; ++j)
#pragma GCC unroll 4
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
// otherwise. bounds: the slabs' (z's own: for z's limits, lo and hi are those).
template <int N>
bool facet_fiber(const ZonotopeFacets<N>& z, const SlabBounds bounds, const float (&a)[4],
                 const float (&target)[N], const float (&lo)[N], const float (&hi)[N],
                 float (&u)[N]) {
  static_assert(N <= 16, "motor bits in std::uint16_t");
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  // held there, whatever a slab says: for z's own bounds (its limits), z's cached bits
  const unsigned stopped = own_bounds(z, bounds) ? z.stopped : detail::equal_motors(lo, hi);
#else
  unsigned stopped = 0u;  // equal_motors' bits, a branch per motor (a stopped one is rare; z's
  // cached bits cost more on the Cortex-M4's failed-rotor vectors than they save)
  for (int i = 0; i < N; ++i) {
    if (__builtin_expect(lo[i] == hi[i], 0)) stopped |= 1u << i;
  }
#endif
  int slab[kMaxTouched];
  bool top[kMaxTouched];
  const int touched = detail::touched_slabs(z, bounds, a, slab, top);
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
  const float* g[4] = {z.g[0], z.g[0], z.g[0], z.g[0]};  // the free motors' generators
  int r = 0;
  for (unsigned bits = loose; bits != 0u; bits &= bits - 1u, ++r) {
    if (r == 4) return false;  // more than 4 free motors
    free[r] = __builtin_ctz(bits);
    g[r] = z.g[free[r]];
  }
  float x[4] = {};
  if (!detail::free_motors(g, r, rest, x)) return false;
  if (r == 4 && !detail::nearest_on_line(g, free, target, lo, hi, x)) return false;
  for (int q = 0; q < r; ++q) {
    const int i = free[q];
    if (!(x[q] >= lo[i] - kFiberResidual && x[q] <= hi[i] + kFiberResidual)) return false;
  }
  int i = 0;  // hi where a slab holds the motor there, else lo (then the free motors)
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  for (; i + 4 <= N; i += 4) {  // u may be target: written only now, no vector read after
    const __m128i bit = _mm_set_epi32(8, 4, 2, 1);
    const __m128i on = _mm_set1_epi32(static_cast<int>(at_hi >> i));
    const __m128 pick = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(on, bit), bit));
    _mm_storeu_ps(u + i, _mm_or_ps(_mm_and_ps(pick, _mm_loadu_ps(hi + i)),
                                   _mm_andnot_ps(pick, _mm_loadu_ps(lo + i))));
  }
#endif
  const int rest_from = i;  // the motors left: lo, then hi by at_hi's bits (Thumb-2's best)
  for (; i < N; ++i) u[i] = lo[i];
  for (unsigned bits = at_hi >> rest_from << rest_from; bits != 0u; bits &= bits - 1u) {
    const int h = __builtin_ctz(bits);
    u[h] = hi[h];
  }
  for (int q = 0; q < r; ++q) u[free[q]] = x[q];
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
