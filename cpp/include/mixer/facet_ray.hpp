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
#include "mixer/zonotope.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr float kParallelRay = 1e-6f;  // |n.v| / |v| below: the slab does not bound

// A level's question: x = f + lambda v with yaw free over [yaw_a, yaw_b] (yaw_a <= yaw_b)
// and thrust over [0, t_hi], the normals [from, to); v has |v| = v_norm. Which components
// of f and v can be nonzero and which segments are free is the level's shape
// (facet_interval's template arguments): the loop does only that arithmetic.
struct FacetRay {
  float f[4];
  float v[4];
  float v_norm;
  float yaw_a, yaw_b, t_hi;
  int from, to;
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

// [lambda_lo, lambda_hi]: the lambdas whose x lies in every slab of the ray's normals
// (a multiple of 4 of them). Per slab: the bounds widened by the free segments (-n_yaw y
// over [yaw_a, yaw_b], -n_t t over [0, t_hi]), then lambda n.v in [lower - n.f, upper - n.f].
// kF, kV: the components of f and v that may be nonzero (kF = 0: f = 0); kLow: lambda_lo
// wanted (else -3e38: a scale's level reads only how far it may rise).
template <unsigned kF, unsigned kV, bool kYaw, bool kThrust, bool kLow, int N>
void facet_interval(const ZonotopeFacets<N>& z, const float* lower, const float* upper,
                    const FacetRay& r, float& lambda_lo, float& lambda_hi) {
  const float eps = kParallelRay * r.v_norm;
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  const __m128 one = _mm_set1_ps(1.0f);
  const __m128 ya = _mm_set1_ps(r.yaw_a), yb = _mm_set1_ps(r.yaw_b), th = _mm_set1_ps(r.t_hi);
  const __m128 eps_hi = _mm_set1_ps(eps), eps_lo = _mm_set1_ps(-eps);
  const __m128 far_lo = _mm_set1_ps(-3.0e38f), far_hi = _mm_set1_ps(3.0e38f);
  __m128 lam_lo = far_lo, lam_hi = far_hi;
  for (int k = r.from; k < r.to; k += 4) {
    const __m128 n[4] = {_mm_load_ps(&z.n[0][k]), _mm_load_ps(&z.n[1][k]),
                         _mm_load_ps(&z.n[2][k]), _mm_load_ps(&z.n[3][k])};
    __m128 l = _mm_loadu_ps(lower + k), h = _mm_loadu_ps(upper + k);
    if constexpr (kYaw) {  // max of n_yaw y over the segment: y_b n+ + y_a n-; min: the other
      const __m128 pos = _mm_load_ps(&z.yaw_pos[k]), neg = _mm_load_ps(&z.yaw_neg[k]);
      l = _mm_sub_ps(l, _mm_add_ps(_mm_mul_ps(yb, pos), _mm_mul_ps(ya, neg)));
      h = _mm_sub_ps(h, _mm_add_ps(_mm_mul_ps(ya, pos), _mm_mul_ps(yb, neg)));
    }
    if constexpr (kThrust) {
      l = _mm_sub_ps(l, _mm_mul_ps(th, _mm_load_ps(&z.thrust_pos[k])));
      h = _mm_sub_ps(h, _mm_mul_ps(th, _mm_load_ps(&z.thrust_neg[k])));
    }
    if constexpr (kF != 0u) {
      const __m128 nf = dot4<kF>(n, r.f);
      l = _mm_sub_ps(l, nf);
      h = _mm_sub_ps(h, nf);
    }
    const __m128 nv = dot4<kV>(n, r.v);
    const __m128 bounds = _mm_or_ps(_mm_cmpgt_ps(nv, eps_hi), _mm_cmplt_ps(nv, eps_lo));
    const __m128 inv = _mm_and_ps(bounds, _mm_div_ps(one, nv));
    const __m128 x = _mm_mul_ps(l, inv), y = _mm_mul_ps(h, inv);
    if constexpr (kLow) {
      lam_lo = _mm_max_ps(_mm_or_ps(_mm_and_ps(bounds, _mm_min_ps(x, y)),
                                    _mm_andnot_ps(bounds, far_lo)), lam_lo);
    }
    lam_hi = _mm_min_ps(_mm_or_ps(_mm_and_ps(bounds, _mm_max_ps(x, y)),
                                  _mm_andnot_ps(bounds, far_hi)), lam_hi);
  }
  alignas(16) float lows[4], highs[4];
  _mm_store_ps(lows, lam_lo);
  _mm_store_ps(highs, lam_hi);
  lambda_lo = lane_max(lane_max(lows[0], lows[1]), lane_max(lows[2], lows[3]));
  lambda_hi = lane_min(lane_min(highs[0], highs[1]), lane_min(highs[2], highs[3]));
#else
  float lam_lo = -3.0e38f, lam_hi = 3.0e38f;
  for (int k = r.from; k < r.to; ++k) {
    const float n[4] = {z.n[0][k], z.n[1][k], z.n[2][k], z.n[3][k]};
    float l = lower[k], h = upper[k];
    if constexpr (kYaw) {
      const float pos = z.yaw_pos[k], neg = z.yaw_neg[k];
      l = l - (r.yaw_b * pos + r.yaw_a * neg), h = h - (r.yaw_a * pos + r.yaw_b * neg);
    }
    if constexpr (kThrust) {
      l = l - r.t_hi * z.thrust_pos[k], h = h - r.t_hi * z.thrust_neg[k];
    }
    if constexpr (kF != 0u) {
      const float nf = dot1<kF>(n, r.f);
      l = l - nf, h = h - nf;
    }
    const float nv = dot1<kV>(n, r.v);
    const bool bounds = nv > eps || nv < -eps;
    const float inv = bounds ? 1.0f / nv : 0.0f;
    const float x = l * inv, y = h * inv;
    if constexpr (kLow) lam_lo = lane_max(bounds ? lane_min(x, y) : -3.0e38f, lam_lo);
    lam_hi = lane_min(bounds ? lane_max(x, y) : 3.0e38f, lam_hi);
  }
  lambda_lo = lam_lo, lambda_hi = lam_hi;
#endif
}

// True when x (roll, pitch, yaw, thrust) lies in every slab of E alone: in Z.
template <int N>
bool in_zonotope(const ZonotopeFacets<N>& z, const float* lower, const float* upper,
                 const float (&x)[4]) {
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  __m128 out = _mm_setzero_ps();
  for (int k = z.begin[1]; k < z.begin[2]; k += 4) {
    const __m128 n[4] = {_mm_load_ps(&z.n[0][k]), _mm_load_ps(&z.n[1][k]),
                         _mm_load_ps(&z.n[2][k]), _mm_load_ps(&z.n[3][k])};
    const __m128 nx = dot4<15u>(n, x);
    out = _mm_or_ps(out, _mm_or_ps(_mm_cmplt_ps(nx, _mm_loadu_ps(lower + k)),
                                   _mm_cmpgt_ps(nx, _mm_loadu_ps(upper + k))));
  }
  return _mm_movemask_ps(out) == 0;
#else
  bool inside = true;
  for (int k = z.begin[1]; k < z.begin[2]; ++k) {
    const float n[4] = {z.n[0][k], z.n[1][k], z.n[2][k], z.n[3][k]};
    const float nx = dot1<15u>(n, x);
    inside &= !(nx < lower[k]) && !(nx > upper[k]);
  }
  return inside;
#endif
}

}  // namespace detail

MIXER_FP_STRICT_END
}  // namespace mixer
