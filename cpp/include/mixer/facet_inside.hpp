// Point tests of the prioritized allocator's closed form (prioritized_facets.hpp): a point
// inside Z (the demand's own test), a scale level's ray reaching lambda = 1 with no ratio
// taken, and the motor-wise tests and clamp of the tie-break, 4 motors at a time. SSE2 and
// portable loops equal bit for bit (the same comparisons and operations in the same order).
#pragma once

#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
#include <emmintrin.h>
#endif

#include "mixer/clip.hpp"
#include "mixer/facet_ray.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/vectors.hpp"
#include "mixer/zonotope.hpp"
#include "mixer/zonotope_bounds.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {
namespace detail {

// x = clamp_value(v, lo, hi) per motor (dim N; x may be v): max, then min, as maxps and
// minps round and order them (a NaN becomes lo), so the SSE2 loop equals the scalar one.
template <int N>
MIXER_INLINE void clamp_motors(const float (&v)[N], const float (&lo)[N], const float (&hi)[N],
                               float (&x)[N]) {
  int i = 0;
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  for (; i + 4 <= N; i += 4) {
    const __m128 raised = _mm_max_ps(_mm_loadu_ps(v + i), _mm_loadu_ps(lo + i));
    _mm_storeu_ps(x + i, _mm_min_ps(raised, _mm_loadu_ps(hi + i)));
  }
#endif
  for (; i < N; ++i) x[i] = clamp_value(v[i], lo[i], hi[i]);
}

// Bit i set when v_i is not within [lo_i, hi_i] (a NaN v_i too; dim N <= 16), 4 at a time
// where SSE2 is (cmpnge and cmpnle: the negated comparisons, as !(v >= lo) | !(v <= hi)).
template <int N>
MIXER_INLINE unsigned outside_motors(const float* v, const float (&lo)[N], const float (&hi)[N]) {
  unsigned outside = 0u;
  int i = 0;
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  for (; i + 4 <= N; i += 4) {
    const __m128 x = _mm_loadu_ps(v + i);
    const __m128 out = _mm_or_ps(_mm_cmpnge_ps(x, _mm_loadu_ps(lo + i)),
                                 _mm_cmpnle_ps(x, _mm_loadu_ps(hi + i)));
    outside |= static_cast<unsigned>(_mm_movemask_ps(out)) << i;
  }
#endif
  for (; i < N; ++i) outside |= static_cast<unsigned>(!(v[i] >= lo[i]) | !(v[i] <= hi[i])) << i;
  return outside;
}

// Bit i set when lo_i = hi_i (a stopped motor; dim N <= 16), 4 at a time where SSE2 is.
template <int N>
MIXER_INLINE unsigned equal_motors(const float (&lo)[N], const float (&hi)[N]) {
  unsigned equal = 0u;
  int i = 0;
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  for (; i + 4 <= N; i += 4) {
    const __m128 same = _mm_cmpeq_ps(_mm_loadu_ps(lo + i), _mm_loadu_ps(hi + i));
    equal |= static_cast<unsigned>(_mm_movemask_ps(same)) << i;
  }
#endif
  for (; i < N; ++i) equal |= static_cast<unsigned>(lo[i] == hi[i]) << i;
  return equal;
}

// True when lambda = 1 is in the level's interval by slabs [from, to) of one class: x = f + v
// inside every slab, the bounds widened as facet_interval widens them (f = 0, kF = 0: level
// 1's first test, the common saturated case, with no ratio taken); else miss = the slab it
// failed at (portable loop only: SSE2 reads the class whole). A slab that does not bound is
// tested as well: a false only sends the level to the ratios (attitude_scale).
template <unsigned kV, bool kYaw, bool kThrust, int N>
MIXER_INLINE bool facet_holds(const ZonotopeFacets<N>& z, const SlabBounds& bounds,
                              const FacetRay& r, int from, int to, int& miss) {
  const float* widen_lo = r.yaw < 0.0f ? z.yaw_neg : z.yaw_pos;  // as facet_interval
  const float* widen_hi = r.yaw < 0.0f ? z.yaw_pos : z.yaw_neg;
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  const __m128 yaw = _mm_set1_ps(r.yaw), th = _mm_set1_ps(r.t_hi);
  __m128 out = _mm_setzero_ps();
  for (int k = from; k < to; k += 4) {
    __m128 n[4], l, h;
    widened_slabs4<kYaw, kThrust>(z, bounds, widen_lo, widen_hi, yaw, th, k, n, l, h);
    const __m128 nv = dot4<kV>(n, r.v);
    out = _mm_or_ps(out, _mm_or_ps(_mm_cmplt_ps(nv, l), _mm_cmpgt_ps(nv, h)));
  }
  static_cast<void>(miss);
  return _mm_movemask_ps(out) == 0;
#else
  for (int k = from; k < to; ++k) {
    const float n[4] = {z.n[0][k], z.n[1][k], z.n[2][k], z.n[3][k]};
    float l = bounds.low(k), h = bounds.high(k);
    if constexpr (kYaw) l = l - r.yaw * widen_lo[k], h = h - r.yaw * widen_hi[k];
    if constexpr (kThrust) l = l - r.t_hi * z.thrust_pos[k], h = h - r.t_hi * z.thrust_neg[k];
    const float nv = dot1<kV>(n, r.v);
    if (nv < l || nv > h) return miss = k, false;
  }
  return true;
#endif
}

// kMissTold: facet_holds tells the slab it failed at (SSE2 reads a class whole, 4 at a time).
// kSureThrust: level 3 always first tries t = d_t (prioritized_facets.hpp): on SSE2 that test
// costs less than half the level; one slab at a time it lost more where it failed (the
// Cortex-M4's saturating vectors, tests/test_firmware.py) than it saved, so there only
// after level 1's like test held
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
inline constexpr bool kMissTold = false, kSureThrust = true;
#else
inline constexpr bool kMissTold = true, kSureThrust = false;
#endif

// The least ratio of level 1's ray r (f = 0, v = d_att) over the slabs from `from` on.
template <int N>
MIXER_INLINE float attitude_ratio(const ZonotopeFacets<N>& z, const SlabBounds& bounds,
                                  const FacetRay& r, int from) {
  const int* b = z.begin;  // the classes: with e_yaw, E alone, with e_thrust, with both
  const auto at = [from](int start) { return kMissTold && from > start ? from : start; };
  LambdaRange range;
  facet_interval<0u, kRollPitch, false, true, false>(z, bounds, r, at(b[0]), b[1], range);
  facet_interval<0u, kRollPitch, true, true, false>(z, bounds, r, at(b[1]), b[2], range);
  facet_interval<0u, kRollPitch, true, false, false>(z, bounds, r, at(b[2]), b[3], range);
  facet_interval<0u, kRollPitch, false, false, false>(z, bounds, r, at(b[3]), b[4], range);
  float lo, hi;
  range.read(lo, hi);
  return hi;
}

// Level 1's s_att (prioritized_facets.hpp): 1 when d_att holds in every slab; else the
// least ratio, read from the first slab not seen to hold on. A slab that held (n.v <= h
// for n.v > 0, and so for < 0) has h fl(1/n.v) >= 1 - 2^-24 as rounded, so a least ratio
// below that is every slab's; at or above it (one rounding to within an ulp of 1) all are
// read, as the ratios alone would: bit for bit the same s_att.
template <int N>
MIXER_INLINE float attitude_scale(const ZonotopeFacets<N>& z, const SlabBounds& bounds,
                                  const FacetRay& r) {
  const int* b = z.begin;
  int k = b[0];  // the first slab not seen to hold
  if (facet_holds<kRollPitch, false, true>(z, bounds, r, b[0], b[1], k) &&
      facet_holds<kRollPitch, true, true>(z, bounds, r, b[1], b[2], k) &&
      facet_holds<kRollPitch, true, false>(z, bounds, r, b[2], b[3], k) &&
      facet_holds<kRollPitch, false, false>(z, bounds, r, b[3], b[4], k))
    return 1.0f;
  float hi = attitude_ratio(z, bounds, r, k);
  if (kMissTold && !(hi < 0.99999994f) && k != b[0]) hi = attitude_ratio(z, bounds, r, b[0]);
  return clamp_value(hi, 0.0f, 1.0f);
}

// True when x (roll, pitch, yaw, thrust; the components kX) lies in every slab of E alone: in
// Z. A saturating demand is usually out of several slabs: the first group of 4 out ends it.
// touching: x within kTouching of one bound of a slab (facet_fiber.hpp's touched_slabs, the
// same test): false, x is inside Z and the tie-break has no face to read. kSure: with
// kSureInside to spare at both bounds (the padding's zero normals not tested), no touching.
template <unsigned kX, bool kSure, int N>
MIXER_INLINE_ON_SIMD bool in_zonotope(const ZonotopeFacets<N>& z, const SlabBounds bounds,
                                      const float (&x)[4], bool& touching) {
  int one = 0;
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  const __m128 tol = _mm_set1_ps(kTouching), sure = _mm_set1_ps(kSureInside);
  for (int k = z.begin[1]; k < z.begin[2]; k += 4) {
    const __m128 n[4] = {_mm_load_ps(&z.n[0][k]), _mm_load_ps(&z.n[1][k]),
                         _mm_load_ps(&z.n[2][k]), _mm_load_ps(&z.n[3][k])};
    const __m128 nx = dot4<kX>(n, x);
    __m128 l = bounds.low4(k), h = bounds.high4(k);
    if constexpr (kSure) l = _mm_add_ps(l, sure), h = _mm_sub_ps(h, sure);
    const __m128 out = _mm_or_ps(_mm_cmplt_ps(nx, l), _mm_cmpgt_ps(nx, h));
    const int m = _mm_movemask_ps(out);  // kSure: not the padding's lanes, from e_end on
    if ((kSure && k + 4 > z.e_end ? m & ((1 << (z.e_end - k)) - 1) : m) != 0) return false;
    if constexpr (!kSure) {
      one |= _mm_movemask_ps(_mm_xor_ps(_mm_cmple_ps(_mm_sub_ps(h, nx), tol),
                                        _mm_cmple_ps(_mm_sub_ps(nx, l), tol)));
    }
  }
#else
  for (int k = z.begin[1]; k < z.e_end; ++k) {  // (the padding: in, touching none)
    const float n[4] = {z.n[0][k], z.n[1][k], z.n[2][k], z.n[3][k]};
    const float nx = dot1<kX>(n, x);
    float l = bounds.low(k), h = bounds.high(k);
    if constexpr (kSure) l = l + kSureInside, h = h - kSureInside;
    if (nx < l || nx > h) return false;
    if constexpr (!kSure) one |= (h - nx <= kTouching) != (nx - l <= kTouching);
  }
#endif
  touching = one != 0;
  return true;
}

}  // namespace detail

MIXER_FP_STRICT_END
}  // namespace mixer
