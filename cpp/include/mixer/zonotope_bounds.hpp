// The bounds of the closed form's slabs (zonotope.hpp) for a set of limits: the support
// function of Z = {E u : lo <= u <= hi} along each normal, once per set of limits (cached
// with the tables), or per cycle from the cached one for the motors whose limits differ (a
// failed rotor); and T_0's interval, the thrusts with roll = pitch = yaw = 0.
#pragma once

#include "mixer/fp_strict.hpp"
#include "mixer/zonotope.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// |n.E_i| below: motor i lies in the slab's face, its term exactly 0 (not a rounding residue
// that would give a face of zero width a width, and a ray along it a step)
inline constexpr float kInSlabFace = 1e-6f;

// n_k . E_i, 0 when below kInSlabFace.
template <int N>
float slab_term(const ZonotopeFacets<N>& z, int k, int i) {
  const float c = z.n[0][k] * z.g[i][0] + z.n[1][k] * z.g[i][1] + z.n[2][k] * z.g[i][2] +
                  z.n[3][k] * z.g[i][3];
  return c < kInSlabFace && c > -kInSlabFace ? 0.0f : c;
}

// The slab bounds for the limits lo, hi (dim N): the support function of Z per normal.
template <int N>
void zonotope_bounds(const ZonotopeFacets<N>& z, const float (&lo)[N], const float (&hi)[N],
                     float (&lower)[ZonotopeFacets<N>::K], float (&upper)[ZonotopeFacets<N>::K]) {
  for (int k = 0; k < z.begin[4]; ++k) {
    float l = 0.0f, h = 0.0f;
    for (int i = 0; i < N; ++i) {
      const float c = slab_term(z, k, i);
      const float a = c * lo[i], b = c * hi[i];
      l += a < b ? a : b;
      h += a < b ? b : a;
    }
    lower[k] = l, upper[k] = h;
  }
}

// The bounds for limits lo, hi (dim N) from the cached ones: only the motors whose limits
// differ (a failed rotor) change their term of the support function. Into lower, upper.
template <int N>
void zonotope_bounds_changed(const ZonotopeFacets<N>& z, const float (&lo)[N],
                             const float (&hi)[N], float (&lower)[ZonotopeFacets<N>::K],
                             float (&upper)[ZonotopeFacets<N>::K]) {
  for (int k = 0; k < z.begin[4]; ++k) lower[k] = z.lower[k], upper[k] = z.upper[k];
  for (int i = 0; i < N; ++i) {
    if (lo[i] == z.lo[i] && hi[i] == z.hi[i]) continue;
    for (int k = 0; k < z.begin[4]; ++k) {
      const float c = slab_term(z, k, i);
      const float a = c * z.lo[i], b = c * z.hi[i], a2 = c * lo[i], b2 = c * hi[i];
      lower[k] = (lower[k] - (a < b ? a : b)) + (a2 < b2 ? a2 : b2);
      upper[k] = (upper[k] - (a < b ? b : a)) + (a2 < b2 ? b2 : a2);
    }
  }
}

// T_0's interval for the bounds lower, upper: the t with (0, 0, 0, t) in Z, by the slabs
// of E alone; t_lo > t_hi when no output zeroes roll, pitch and yaw.
template <int N>
void zonotope_t0(const ZonotopeFacets<N>& z, const float* lower, const float* upper,
                 float& t_lo, float& t_hi) {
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

// Caches the bounds and T_0's interval for the limits lo, hi (dim N).
template <int N>
void set_zonotope_limits(ZonotopeFacets<N>& z, const float (&lo)[N], const float (&hi)[N]) {
  for (int i = 0; i < N; ++i) z.lo[i] = lo[i], z.hi[i] = hi[i];
  zonotope_bounds(z, lo, hi, z.lower, z.upper);
  zonotope_t0(z, z.lower, z.upper, z.t0_lo, z.t0_hi);
}

MIXER_FP_STRICT_END
}  // namespace mixer
