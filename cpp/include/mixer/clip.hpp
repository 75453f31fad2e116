// The clip algorithm (docs/mixer.md section 3): x = mix @ d, then x_i = clamp(x_i, lo_i, hi_i).
// Motor outputs are normalized thrust; lo and hi already include idle and stopped motors.
#pragma once

#include <Eigen/Core>

#include "mixer/tables.hpp"
#include "mixer/vectors.hpp"

namespace mixer {

// clamp(value, lo, hi) for lo <= hi, as max then min; a NaN value becomes lo.
MIXER_INLINE float clamp_value(float value, float lo, float hi) {
  const float raised = value > lo ? value : lo;
  return raised < hi ? raised : hi;
}

// x_i = clamp(x_i, lo_i, hi_i), dim N, for lo <= hi. Written lo.max(x): Eigen's max keeps
// std::max's NaN rule (the first argument wins), so a NaN x_i becomes lo_i.
template <int N>
MIXER_INLINE MotorVector<N> clamp_to_limits(const MotorVector<N>& x, const MotorVector<N>& lo,
                                            const MotorVector<N>& hi) {
  static_assert(N >= 1 && N <= kMaxRotors, "rotor count must be in [1, 16]");
  return hi.min(lo.max(x));
}

// x = mix @ demand, column by column in table order. mix: N x M (command units ->
// normalized thrust); demand: dim M, command units. Returns x, dim N. Written out rather
// than as an Eigen product, whose small-size evaluator GCC leaves out of line at -O2.
template <int N, int M>
MIXER_INLINE MotorVector<N> mix_linear(const Eigen::Matrix<float, N, M>& mix,
                                       const float (&demand)[M]) {
  static_assert(M >= 1 && M <= kMaxAxes, "axis count must be in [1, 6]");
  MotorVector<N> x = mix.col(0).array() * demand[0];
  for (int j = 1; j < M; ++j) {
    x += mix.col(j).array() * demand[j];
  }
  return x;
}

// The whole clip algorithm: lo, hi dim N, normalized thrust. Returns x, dim N.
template <int N, int M>
MIXER_INLINE MotorVector<N> clip_mix(const Eigen::Matrix<float, N, M>& mix,
                                     const float (&demand)[M], const MotorVector<N>& lo,
                                     const MotorVector<N>& hi) {
  return clamp_to_limits(mix_linear(mix, demand), lo, hi);
}

}  // namespace mixer
