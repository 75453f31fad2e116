// The tie-break's answer without its iterations when a* lies on the boundary of Z
// (prioritized_facets.hpp, docs/prioritized.md section 3): a slab of zonotope.hpp that a*
// touches, n.a* = upper (or lower), holds every motor with n.E_i > 0 at hi and < 0 at lo
// (or the reverse), as only then does the sum reach its bound. The motors left (those in
// the slab's face, at most 3 and independent) follow from E u = a*: one output achieves
// a*, so it is the tie-break's. Anything less clear (no touching slab, a motor in
// between, 4 free motors, a residual) is left to least_distance.hpp.
#pragma once

#include "mixer/facet_ray.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/small_solve.hpp"
#include "mixer/zonotope.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr float kTouching = 2e-6f;  // n.a* within this of a bound: the slab is touched
inline constexpr float kInFace = 1e-4f;    // |n.E_i| below: motor i lies in the face, free
inline constexpr float kOffFace = 1e-2f;   // |n.E_i| above: held at a limit (between: unclear)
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

// x (dim r <= 4): free motors' outputs with sum_p E_free[p] x_p = rest, by the normal
// equations of 3 of them (for r = 4 one held at 0: a point of the line); false if none solve.
template <int N>
bool free_motors(const ZonotopeFacets<N>& z, const int (&free)[4], int r, const float (&rest)[4],
                 float (&x)[4]) {
  float g[4][4] = {};  // the free motors' generators, gathered
  for (int p = 0; p < r; ++p)
    for (int j = 0; j < 4; ++j) g[p][j] = z.g[free[p]][j];
  for (int drop = r == 4 ? 0 : -1; drop < (r == 4 ? 4 : 0); ++drop) {
    int use[3] = {}, n = 0;
    for (int p = 0; p < r; ++p)
      if (p != drop) use[n++] = p;
    float m[3][3] = {}, b[3] = {}, y[3] = {};
    for (int p = 0; p < n; ++p) {
      const float(&gp)[4] = g[use[p]];
      for (int q = p; q < n; ++q) {  // symmetric: the same products, summed in the same order
        const float(&gq)[4] = g[use[q]];
        m[p][q] = m[q][p] = ((gp[0] * gq[0] + gp[1] * gq[1]) + gp[2] * gq[2]) + gp[3] * gq[3];
      }
      b[p] = ((gp[0] * rest[0] + gp[1] * rest[1]) + gp[2] * rest[2]) + gp[3] * rest[3];
    }
    if (!solve_small(m, b, n, y)) continue;
    bool met = true;
    for (int j = 0; j < 4; ++j) {
      float e = -rest[j];
      for (int p = 0; p < n; ++p) e += g[use[p]][j] * y[p];
      met &= e <= kFiberResidual && e >= -kFiberResidual;
    }
    if (!met) continue;
    for (int p = 0; p < 4; ++p) x[p] = 0.0f;
    for (int p = 0; p < n; ++p) x[use[p]] = y[p];
    return true;
  }
  return false;
}

// x: in, a point of the line of 4 free motors; out, its point nearest target in limits.
template <int N>
bool nearest_on_line(const ZonotopeFacets<N>& z, const int (&free)[4], const float (&target)[N],
                     const float (&lo)[N], const float (&hi)[N], float (&x)[4]) {
  float rows[4][4], w[4];  // E restricted to the free motors, by axis; w: its null vector
  for (int j = 0; j < 4; ++j)
    for (int p = 0; p < 4; ++p) rows[j][p] = z.g[free[p]][j];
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
  signed char held[N];  // -1 at lo, +1 at hi, 0 free
  for (int i = 0; i < N; ++i) held[i] = lo[i] == hi[i] ? -1 : 0;
  int slab[kMaxTouched];
  bool top[kMaxTouched];
  const int touched = detail::touched_slabs(z, lower, upper, a, slab, top);
  if (touched <= 0) return false;  // none (a* inside Z), or more than kMaxTouched
  for (int t = 0; t < touched; ++t) {
    const int k = slab[t];
    for (int i = 0; i < N; ++i) {
      const float c = top[t] ? z.term[i][k] : -z.term[i][k];  // 0 below kInSlabFace
      const float size = c < 0.0f ? -c : c;
      if (size <= kInFace || lo[i] == hi[i]) continue;
      if (size < kOffFace) return false;
      const signed char side = c > 0.0f ? 1 : -1;
      if (held[i] == -side) return false;  // two slabs disagree: not this a*
      held[i] = side;
    }
  }
  int free[4], r = 0;
  float rest[4] = {a[0], a[1], a[2], a[3]};  // a* less what the held motors make
  for (int i = 0; i < N; ++i) {
    if (held[i] == 0 && r == 4) return false;
    if (held[i] == 0) free[r++] = i;
    const float v = held[i] > 0 ? hi[i] : lo[i];
    for (int j = 0; j < 4 && held[i] != 0; ++j) rest[j] -= z.g[i][j] * v;
  }
  float x[4] = {};
  if (!detail::free_motors(z, free, r, rest, x)) return false;
  if (r == 4 && !detail::nearest_on_line(z, free, target, lo, hi, x)) return false;
  for (int p = 0; p < r; ++p) {
    const int i = free[p];
    if (!(x[p] >= lo[i] - kFiberResidual && x[p] <= hi[i] + kFiberResidual)) return false;
  }
  for (int i = 0; i < N; ++i) u[i] = held[i] > 0 ? hi[i] : lo[i];
  for (int p = 0; p < r; ++p) u[free[p]] = x[p];
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
