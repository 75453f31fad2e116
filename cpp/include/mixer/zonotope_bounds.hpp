// The bounds of the closed form's slabs (zonotope.hpp) for a set of limits: the support
// function of Z = {E u : lo <= u <= hi} along each normal, once per set of limits (cached
// with the tables), or per cycle from the cached one for the motors whose limits differ (a
// failed rotor); and T_0's interval, the thrusts with roll = pitch = yaw = 0. constexpr:
// the cached bounds are part of a Mixer built at compile time.
#pragma once

#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
#include <emmintrin.h>
#endif

#include "mixer/config.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/vectors.hpp"
#include "mixer/zonotope.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// The slab bounds for the limits lo, hi (dim N): the support function of Z per normal.
template <int N>
constexpr void zonotope_bounds(const ZonotopeFacets<N>& z, const float (&lo)[N],
                               const float (&hi)[N], float (&lower)[ZonotopeFacets<N>::K],
                               float (&upper)[ZonotopeFacets<N>::K]) {
  for (int k = 0; k < z.begin[4]; ++k) {
    float l = 0.0f, h = 0.0f;
    for (int i = 0; i < N; ++i) {
      const float c = z.term[i][k];
      const float a = c * lo[i], b = c * hi[i];
      l += a < b ? a : b;
      h += a < b ? b : a;
    }
    lower[k] = l, upper[k] = h;
  }
}

// The bounds for limits lo, hi (dim N) from the cached ones: only the motors whose limits
// differ (a failed rotor) change their term of the support function. Into lower, upper;
// the number of motors that differ, and the last of them (-1 if none). Out of line, as
// zonotope_t0: zonotope_cycle_bounds stays small enough to be inlined in the cycle, where a
// stopped rotor's cached bounds then cost no call.
template <int N>
MIXER_NOINLINE constexpr int zonotope_bounds_changed(const ZonotopeFacets<N>& z,
                                                     const float (&lo)[N], const float (&hi)[N],
                                                     float (&lower)[ZonotopeFacets<N>::K],
                                                     float (&upper)[ZonotopeFacets<N>::K],
                                                     int& motor) {
  const float* from_lower = z.lower;  // the first motor's pass reads the cache: no copy
  const float* from_upper = z.upper;
  int changed = 0;
  motor = -1;
  for (int i = 0; i < N; ++i) {
    if (lo[i] == z.lo[i] && hi[i] == z.hi[i]) continue;
    const float* c = z.term[i];
    for (int k = 0; k < z.begin[4]; ++k) {
      const float a = c[k] * z.lo[i], b = c[k] * z.hi[i], a2 = c[k] * lo[i], b2 = c[k] * hi[i];
      lower[k] = (from_lower[k] - (a < b ? a : b)) + (a2 < b2 ? a2 : b2);
      upper[k] = (from_upper[k] - (a < b ? b : a)) + (a2 < b2 ? b2 : a2);
    }
    from_lower = lower, from_upper = upper;
    ++changed, motor = i;
  }
  for (int k = 0; k < z.begin[4] && changed == 0; ++k) {
    lower[k] = z.lower[k], upper[k] = z.upper[k];
  }
  return changed;
}

// The slab bounds a cycle reads where they are cached (for z's limits, or with one motor
// stopped): read in place.
struct SlabBounds {
  const float* lower;
  const float* upper;
  constexpr float low(int k) const { return lower[k]; }
  constexpr float high(int k) const { return upper[k]; }
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  MIXER_INLINE __m128 low4(int k) const { return _mm_loadu_ps(lower + k); }
  MIXER_INLINE __m128 high4(int k) const { return _mm_loadu_ps(upper + k); }
#endif
};

// True for the bounds of z's own limits (z's cached motor bits hold for them).
template <int N>
constexpr bool own_bounds(const ZonotopeFacets<N>& z, const SlabBounds& bounds) {
  return bounds.lower == z.lower;
}

// T_0's interval for the bounds: the t with (0, 0, 0, t) in Z, by the slabs
// of E alone; t_lo > t_hi when no output zeroes roll, pitch and yaw.
template <int N>
MIXER_NOINLINE constexpr void zonotope_t0(const ZonotopeFacets<N>& z, const SlabBounds& bounds,
                                          float& t_lo, float& t_hi) {
  t_lo = -3.0e38f, t_hi = 3.0e38f;
  for (int k = z.begin[1]; k < z.begin[2]; ++k) {
    const float nt = z.n[3][k];
    const bool crosses = nt > kSameNormal || nt < -kSameNormal;
    const float lower = bounds.low(k), upper = bounds.high(k);
    const float a = crosses ? lower / nt : -3.0e38f, b = crosses ? upper / nt : 3.0e38f;
    const bool out = !crosses && (lower > kSameNormal || upper < -kSameNormal);
    t_lo = out ? 3.0e38f : (a < b ? (a > t_lo ? a : t_lo) : (b > t_lo ? b : t_lo));
    t_hi = a < b ? (b < t_hi ? b : t_hi) : (a < t_hi ? a : t_hi);
  }
}

// True when the default level order holds for `config` (attitude before thrust before yaw;
// force has no demand in a flat table).
inline bool facet_order(const MixerConfig& config) {
  int at[4] = {};
  for (int k = 0; k < 4; ++k) at[static_cast<int>(config.order[k])] = k;
  return at[static_cast<int>(Group::Attitude)] < at[static_cast<int>(Group::Thrust)] &&
         at[static_cast<int>(Group::Thrust)] < at[static_cast<int>(Group::Yaw)];
}

// Which cached bounds the limits lo, hi have: -1 z's own, i those with motor i stopped (the
// one motor that differs, at 0, 0), -2 none.
template <int N>
MIXER_INLINE int cached_bounds(const ZonotopeFacets<N>& z, const float (&lo)[N],
                               const float (&hi)[N]) {
  int differ = 0;  // limits other than the cached ones (a failed rotor)
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  for (int i = 0; i < N; ++i) differ += (lo[i] != z.lo[i]) | (hi[i] != z.hi[i]);  // 4-wide
#else
  for (int i = 0; i < N && differ == 0; ++i) differ = (lo[i] != z.lo[i]) | (hi[i] != z.hi[i]);
#endif
  int count = 0, motor = -1;
  for (int i = 0; i < N && differ != 0; ++i) {
    const bool differs = lo[i] != z.lo[i] || hi[i] != z.hi[i];
    count += differs, motor = differs ? i : motor;
  }
  return count == 0 || (count == 1 && lo[motor] == 0.0f && hi[motor] == 0.0f) ? motor : -2;
}

// Caches the bounds and T_0's interval for the limits lo, hi (dim N), and the same with
// each motor stopped (the others at lo, hi), the failed-rotor cycle's common case.
template <int N>
constexpr void set_zonotope_limits(ZonotopeFacets<N>& z, const float (&lo)[N],
                                   const float (&hi)[N]) {
  z.stopped = 0u;
  for (int i = 0; i < N; ++i) z.lo[i] = lo[i], z.hi[i] = hi[i], z.stopped |= (lo[i] == hi[i]) << i;
  zonotope_bounds(z, lo, hi, z.lower, z.upper);
  zonotope_t0(z, SlabBounds{z.lower, z.upper}, z.t0_lo, z.t0_hi);
  float stop_lo[N] = {}, stop_hi[N] = {};
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      stop_lo[j] = j == i ? 0.0f : lo[j];
      stop_hi[j] = j == i ? 0.0f : hi[j];
    }
    int motor = -1;
    zonotope_bounds_changed(z, stop_lo, stop_hi, z.stopped_lower[i], z.stopped_upper[i], motor);
    zonotope_t0(z, SlabBounds{z.stopped_lower[i], z.stopped_upper[i]}, z.t0_stopped[i][0],
                z.t0_stopped[i][1]);
  }
}

MIXER_FP_STRICT_END
}  // namespace mixer
