// The bounds of the closed form's slabs (zonotope.hpp) for a set of limits: the support
// function of Z = {E u : lo <= u <= hi} along each normal, once per set of limits (cached
// with the tables), or per cycle from the cached one for the motors whose limits differ (a
// failed rotor); and T_0's interval, the thrusts with roll = pitch = yaw = 0. constexpr:
// the cached bounds are part of a Mixer built at compile time.
#pragma once

#include "mixer/fp_strict.hpp"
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

// T_0's interval for the bounds lower, upper: the t with (0, 0, 0, t) in Z, by the slabs
// of E alone; t_lo > t_hi when no output zeroes roll, pitch and yaw.
template <int N>
MIXER_NOINLINE constexpr void zonotope_t0(const ZonotopeFacets<N>& z, const float* lower,
                                          const float* upper, float& t_lo, float& t_hi) {
  t_lo = -3.0e38f, t_hi = 3.0e38f;
  for (int k = z.begin[1]; k < z.begin[2]; ++k) {
    const float nt = z.n[3][k];
    const bool crosses = nt > kSameNormal || nt < -kSameNormal;
    const float a = crosses ? lower[k] / nt : -3.0e38f, b = crosses ? upper[k] / nt : 3.0e38f;
    const bool out = !crosses && (lower[k] > kSameNormal || upper[k] < -kSameNormal);
    t_lo = out ? 3.0e38f : (a < b ? (a > t_lo ? a : t_lo) : (b > t_lo ? b : t_lo));
    t_hi = a < b ? (b < t_hi ? b : t_hi) : (a < t_hi ? a : t_hi);
  }
}

// Caches the bounds and T_0's interval for the limits lo, hi (dim N), and the same with
// each motor stopped (the others at lo, hi), the failed-rotor cycle's common case.
template <int N>
constexpr void set_zonotope_limits(ZonotopeFacets<N>& z, const float (&lo)[N],
                                   const float (&hi)[N]) {
  z.stopped = 0u;
  for (int i = 0; i < N; ++i) z.lo[i] = lo[i], z.hi[i] = hi[i], z.stopped |= (lo[i] == hi[i]) << i;
  zonotope_bounds(z, lo, hi, z.lower, z.upper);
  zonotope_t0(z, z.lower, z.upper, z.t0_lo, z.t0_hi);
  float stop_lo[N] = {}, stop_hi[N] = {};
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      stop_lo[j] = j == i ? 0.0f : lo[j];
      stop_hi[j] = j == i ? 0.0f : hi[j];
    }
    int motor = -1;
    zonotope_bounds_changed(z, stop_lo, stop_hi, z.stopped_lower[i], z.stopped_upper[i], motor);
    zonotope_t0(z, z.stopped_lower[i], z.stopped_upper[i], z.t0_stopped[i][0],
                z.t0_stopped[i][1]);
  }
}

// A cycle whose limits lo, hi differ from the cached ones: its bounds (the cached ones of a
// stopped motor, else own_lower, own_upper filled) and T_0's interval.
template <int N>
void zonotope_cycle_bounds(const ZonotopeFacets<N>& z, const float (&lo)[N],
                           const float (&hi)[N], float (&own_lower)[ZonotopeFacets<N>::K],
                           float (&own_upper)[ZonotopeFacets<N>::K], const float*& lower,
                           const float*& upper, float& t_lo, float& t_hi) {
  int changed = 0, motor = -1;
  for (int i = 0; i < N; ++i) {
    const bool differs = lo[i] != z.lo[i] || hi[i] != z.hi[i];
    changed += differs, motor = differs ? i : motor;
  }
  if (changed == 1 && lo[motor] == 0.0f && hi[motor] == 0.0f) {
    lower = z.stopped_lower[motor], upper = z.stopped_upper[motor];
    t_lo = z.t0_stopped[motor][0], t_hi = z.t0_stopped[motor][1];
    return;
  }
  zonotope_bounds_changed(z, lo, hi, own_lower, own_upper, motor);
  lower = own_lower, upper = own_upper;
  zonotope_t0(z, own_lower, own_upper, t_lo, t_hi);
}

MIXER_FP_STRICT_END
}  // namespace mixer
