// The clip algorithm (docs/mixer.md section 3): x = mix @ d, then x_i = clamp(x_i, lo_i, hi_i).
// Motor outputs are normalized thrust; lo and hi already include idle and stopped motors.
//
// Plain float arrays and loops over the motors: GCC's -O2 vectorizer (very-cheap cost model)
// turns a loop of known trip count over local, non-aliased arrays into SSE code without any
// runtime alias check, where Eigen's expression templates at -O2 left the vectors on the stack
// and the products out of line. Every sum keeps its order (no reassociation), so the results
// are the same floats as the straightforward scalar code.
#pragma once
#include "mixer/fp_strict.hpp"
#include "mixer/tables.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// clamp(value, lo, hi) for lo <= hi, as max then min; a NaN value becomes lo.
MIXER_INLINE float clamp_value(float value, float lo, float hi) {
  const float raised = value > lo ? value : lo;
  return raised < hi ? raised : hi;
}

// x_i = clamp(x_i, lo_i, hi_i), dim N, for lo <= hi (a NaN x_i becomes lo_i).
template <int N>
MIXER_INLINE void clamp_to_limits(float (&x)[N], const float (&lo)[N], const float (&hi)[N]) {
  static_assert(N >= 1 && N <= kMaxRotors, "rotor count must be in [1, 16]");
  for (int i = 0; i < N; ++i) {
    x[i] = clamp_value(x[i], lo[i], hi[i]);
  }
}

// x = mix @ demand, column by column in table order. columns: the mix stored by column
// (columns[j] = mix column j, dim N, command units -> normalized thrust), so that every
// step is one contiguous N-vector; demand: dim M, command units. x: dim N.
template <int N, int M>
MIXER_INLINE void mix_linear(const float (&columns)[M][N], const float (&demand)[M],
                             float (&x)[N]) {
  static_assert(M >= 1 && M <= kMaxAxes, "axis count must be in [1, 6]");
  const float d0 = demand[0];
  for (int i = 0; i < N; ++i) {
    x[i] = columns[0][i] * d0;
  }
  MIXER_UNROLL
  for (int j = 1; j < M; ++j) {
    const float dj = demand[j];
    for (int i = 0; i < N; ++i) {
      x[i] += columns[j][i] * dj;
    }
  }
}

// The whole clip algorithm: lo, hi dim N, normalized thrust. x: dim N. One loop over the
// motors, the sum over the axes unrolled in it: each motor's x is summed (in table order,
// as mix_linear) and clamped in registers. (Not unrolled on a Cortex-M: there the common
// clip cycle is clip_cycle_scalar.hpp, and this loop runs the rare ones in less flash.)
template <int N, int M>
MIXER_INLINE void clip_mix(const float (&columns)[M][N], const float (&demand)[M],
                           const float (&lo)[N], const float (&hi)[N], float (&x)[N]) {
  for (int i = 0; i < N; ++i) {
    float sum = columns[0][i] * demand[0];
    MIXER_UNROLL
    for (int j = 1; j < M; ++j) {
      sum += columns[j][i] * demand[j];
    }
    x[i] = clamp_value(sum, lo[i], hi[i]);
  }
}

MIXER_FP_STRICT_END
}  // namespace mixer
