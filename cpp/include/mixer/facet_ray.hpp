// The ray cast of the prioritized allocator's closed form (prioritized_facets.hpp): how far
// a point may move along a ray and stay in a zonotope given as slabs (zonotope.hpp), with
// the yaw and thrust axes free over segments. A 4-wide SSE2 loop and the portable one,
// equal bit for bit (the same operations in the same order per slab; min and max are exact).
#pragma once

#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
#include <emmintrin.h>
#endif

#include "mixer/fp_strict.hpp"
#include "mixer/vectors.hpp"
#include "mixer/zonotope_bounds.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr float kTouching = 2e-6f;  // n.a* within this of a bound: the slab is touched
// A point this far inside every slab of E is in Z with a ball of about this radius (unit
// normals), so in every widened slab, however rounded: 50 times the bounds' rounding
inline constexpr float kSureInside = 1e-4f;

// A level's question: x = f + lambda v with yaw free over f_yaw + [0, yaw] (or [yaw, 0]
// when yaw < 0: every level's segment has an end at f's yaw) and thrust over [0, t_hi]; v
// has |v| = v_norm. Which components of f and v can be nonzero and which segments are free
// is the level's shape (facet_interval's template arguments): the loop does only that.
struct FacetRay {
  float f[4];
  float v[4];
  float v_norm;
  float yaw, t_hi;
};

// Shapes (bit j: component j, roll pitch yaw thrust, may be nonzero).
inline constexpr unsigned kRollPitch = 3u, kYawOnly = 4u, kThrustOnly = 8u;

namespace detail {

// minps / maxps semantics in scalar code, so both loops round alike bit for bit.
MIXER_INLINE float lane_min(float a, float b) { return a < b ? a : b; }
MIXER_INLINE float lane_max(float a, float b) { return a > b ? a : b; }

#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
// n . w over the components in kMask, summed in index order (as dot1 below), unrolled.
template <unsigned kMask, int j = 0>
MIXER_INLINE __m128 dot4(const __m128 (&n)[4], const float (&w)[4], __m128 sum = __m128{}) {
  if constexpr (j == 4) {
    return sum;
  } else if constexpr ((kMask & (1u << j)) == 0u) {
    return dot4<kMask, j + 1>(n, w, sum);
  } else {
    const __m128 term = _mm_mul_ps(n[j], _mm_set1_ps(w[j]));
    constexpr bool first = (kMask & ((1u << j) - 1u)) == 0u;
    return dot4<kMask, j + 1>(n, w, first ? term : _mm_add_ps(sum, term));
  }
}
#endif

// A level's interval of lambda, narrowed class by class (facet_interval), read once.
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
struct LambdaRange {
  __m128 lo = _mm_set1_ps(-3.0e38f), hi = _mm_set1_ps(3.0e38f);
  void read(float& low, float& high) const {
    alignas(16) float lows[4], highs[4];
    _mm_store_ps(lows, lo);
    _mm_store_ps(highs, hi);
    low = lane_max(lane_max(lows[0], lows[1]), lane_max(lows[2], lows[3]));
    high = lane_min(lane_min(highs[0], highs[1]), lane_min(highs[2], highs[3]));
  }
};
#else
struct LambdaRange {
  float lo = -3.0e38f, hi = 3.0e38f;
  void read(float& low, float& high) const { low = lo, high = hi; }
};
#endif

template <unsigned kMask, int j = 0>
MIXER_INLINE float dot1(const float (&n)[4], const float (&w)[4], float sum = 0.0f) {
  if constexpr (j == 4) {
    return sum;
  } else if constexpr ((kMask & (1u << j)) == 0u) {
    return dot1<kMask, j + 1>(n, w, sum);
  } else {
    constexpr bool first = (kMask & ((1u << j) - 1u)) == 0u;
    return dot1<kMask, j + 1>(n, w, first ? n[j] * w[j] : sum + n[j] * w[j]);
  }
}

#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
// Slabs [k, k + 4): their normals n and bounds [l, h] widened by the free segments (-n_yaw y
// over the yaw one, -n_t t over [0, t_hi]): what facet_interval and facet_holds both read.
template <bool kYaw, bool kThrust, int N>
MIXER_INLINE void widened_slabs4(const ZonotopeFacets<N>& z, const SlabBounds& bounds,
                                 const float* widen_lo, const float* widen_hi, __m128 yaw,
                                 __m128 th, int k, __m128 (&n)[4], __m128& l, __m128& h) {
  for (int j = 0; j < 4; ++j) n[j] = _mm_load_ps(&z.n[j][k]);
  l = bounds.low4(k), h = bounds.high4(k);
  if constexpr (kYaw) {
    l = _mm_sub_ps(l, _mm_mul_ps(yaw, _mm_load_ps(widen_lo + k)));
    h = _mm_sub_ps(h, _mm_mul_ps(yaw, _mm_load_ps(widen_hi + k)));
  }
  if constexpr (kThrust) {
    l = _mm_sub_ps(l, _mm_mul_ps(th, _mm_load_ps(&z.thrust_pos[k])));
    h = _mm_sub_ps(h, _mm_mul_ps(th, _mm_load_ps(&z.thrust_neg[k])));
  }
}
#else
// Slab k of facet_interval's portable loop: the bound lambda's upper end meets and b, its
// yaw and thrust widening, then the same for the lower end (kUp, n.v > 0: upper, widen_hi,
// thrust_neg, lower, widen_lo, thrust_pos, as the lane's max(x, y) of the SSE2 loop: l <= h;
// the other way round for n.v < 0). The SSE2 loop's operations in its order: equal bit for bit.
template <unsigned kF, bool kYaw, bool kThrust, bool kLow, bool kUp>
MIXER_INLINE void slab_ratio(const SlabBounds& bounds, const float* const (&b)[4],
                             const FacetRay& r, int k, const float (&n)[4], float inv,
                             float& lam_lo, float& lam_hi) {
  float h = kUp ? bounds.high(k) : bounds.low(k);
  if constexpr (kYaw) h = h - r.yaw * b[0][k];
  if constexpr (kThrust) h = h - r.t_hi * b[1][k];
  const float nf = kF != 0u ? dot1<kF>(n, r.f) : 0.0f;
  if constexpr (kF != 0u) h = h - nf;
  lam_hi = lane_min(h * inv, lam_hi);
  if constexpr (kLow) {
    float l = kUp ? bounds.low(k) : bounds.high(k);
    if constexpr (kYaw) l = l - r.yaw * b[2][k];
    if constexpr (kThrust) l = l - r.t_hi * b[3][k];
    if constexpr (kF != 0u) l = l - nf;
    lam_lo = lane_max(l * inv, lam_lo);
  }
}
#endif

// [lambda_lo, lambda_hi] narrowed to the lambdas whose x lies in every slab of normals
// [from, to) (a multiple of 4 of them, one class of zonotope.hpp). Per slab: the bounds
// widened by the free segments (-n_yaw y over the yaw one, -n_t t over [0, t_hi]), then
// lambda n.v in [lower - n.f, upper - n.f]. kF, kV: the components of f and v that may be
// nonzero (kF = 0: f = 0); kYaw, kThrust: the segments that widen this class (a class
// orthogonal to e_yaw has n_yaw = 0 exactly: nothing to widen); kLow: lambda_lo wanted
// (else untouched: a scale's level reads only how far it may rise).
template <unsigned kF, unsigned kV, bool kYaw, bool kThrust, bool kLow, int N>
MIXER_INLINE void facet_interval(const ZonotopeFacets<N>& z, const SlabBounds& bounds,
                                 const FacetRay& r, int from, int to, LambdaRange& range) {
  const float eps = kParallelRay * r.v_norm;
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  // max of n_yaw y over the segment: yaw n+ (yaw >= 0) or yaw n-; the min: the other
  const float* widen_lo = r.yaw < 0.0f ? z.yaw_neg : z.yaw_pos;
  const float* widen_hi = r.yaw < 0.0f ? z.yaw_pos : z.yaw_neg;
  const __m128 one = _mm_set1_ps(1.0f), yaw = _mm_set1_ps(r.yaw), th = _mm_set1_ps(r.t_hi);
  const __m128 eps_hi = _mm_set1_ps(eps), eps_lo = _mm_set1_ps(-eps);
  const __m128 far_lo = _mm_set1_ps(-3.0e38f), far_hi = _mm_set1_ps(3.0e38f);
  __m128 lam_lo = range.lo, lam_hi = range.hi;
  for (int k = from; k < to; k += 4) {
    __m128 n[4], l, h;
    widened_slabs4<kYaw, kThrust>(z, bounds, widen_lo, widen_hi, yaw, th, k, n, l, h);
    if constexpr (kF != 0u) {
      const __m128 nf = dot4<kF>(n, r.f);
      l = _mm_sub_ps(l, nf);
      h = _mm_sub_ps(h, nf);
    }
    __m128 bounding, inv;
    if constexpr (kV == kThrustOnly) {  // v = e_thrust (level 3): 1 / n.v as below, cached
      inv = _mm_load_ps(&z.thrust_inv[k]), bounding = _mm_cmpneq_ps(inv, _mm_setzero_ps());
    } else {
      const __m128 nv = dot4<kV>(n, r.v);
      bounding = _mm_or_ps(_mm_cmpgt_ps(nv, eps_hi), _mm_cmplt_ps(nv, eps_lo));
      inv = _mm_and_ps(bounding, _mm_div_ps(one, nv));
    }
    const __m128 x = _mm_mul_ps(l, inv), y = _mm_mul_ps(h, inv);
    if constexpr (kLow) {
      lam_lo = _mm_max_ps(_mm_or_ps(_mm_and_ps(bounding, _mm_min_ps(x, y)),
                                    _mm_andnot_ps(bounding, far_lo)), lam_lo);
    }
    lam_hi = _mm_min_ps(_mm_or_ps(_mm_and_ps(bounding, _mm_max_ps(x, y)),
                                  _mm_andnot_ps(bounding, far_hi)), lam_hi);
  }
  range.lo = lam_lo, range.hi = lam_hi;
#else
  // One slab at a time, so a slab that does not bound is skipped, and one path per sign of
  // n.v (slab_ratio): no third compare, no selected loads.
  float lam_lo = range.lo, lam_hi = range.hi;
  const float* widen_lo = r.yaw < 0.0f ? z.yaw_neg : z.yaw_pos;  // as in the loop above
  const float* widen_hi = r.yaw < 0.0f ? z.yaw_pos : z.yaw_neg;
  const float* const up[4] = {widen_hi, z.thrust_neg, widen_lo, z.thrust_pos};
  const float* const down[4] = {widen_lo, z.thrust_pos, widen_hi, z.thrust_neg};
  for (int k = from; k < to; ++k) {
    const float n[4] = {z.n[0][k], z.n[1][k], z.n[2][k], z.n[3][k]};
    const float nv = dot1<kV>(n, r.v);  // (a divide here: fewer instructions than a load)
    if (nv > eps) slab_ratio<kF, kYaw, kThrust, kLow, true>(bounds, up, r, k, n, 1.0f / nv,
                                                            lam_lo, lam_hi);
    else if (nv < -eps) slab_ratio<kF, kYaw, kThrust, kLow, false>(bounds, down, r, k, n,
                                                                   1.0f / nv, lam_lo, lam_hi);
  }
  range.lo = lam_lo, range.hi = lam_hi;
#endif
}

}  // namespace detail

MIXER_FP_STRICT_END
}  // namespace mixer
