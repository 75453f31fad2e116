// What the outputs really produce, and what was not delivered (docs/mixer.md section 5).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "mixer/tables.hpp"
#include "mixer/vectors.hpp"

namespace mixer {

// Saturation feedback tolerance, command units (section 5).
inline constexpr float kSaturationTolerance = 1e-5f;

// achieved = effectiveness @ thrust; unallocated = demand - achieved; saturation +1 if
// sanitized > achieved + tol, -1 if sanitized < achieved - tol, else 0. sanitized is the
// command before clamping, so a clamped demand counts as not delivered.
// effectiveness: M x N; thrust: dim N; sanitized, demand, achieved, unallocated: dim M.
template <int N, int M>
MIXER_INLINE void allocation_feedback(const Eigen::Matrix<float, M, N>& effectiveness,
                                      const MotorVector<N>& thrust, const float (&sanitized)[M],
                                      const float (&demand)[M], float (&achieved)[M],
                                      float (&unallocated)[M], std::int8_t (&saturation)[M]) {
  static_assert(N >= 1 && N <= kMaxRotors, "rotor count must be in [1, 16]");
  static_assert(M >= 1 && M <= kMaxAxes, "axis count must be in [1, 6]");
  // Even and odd motors in two partial sums: half the chain of dependent additions.
  CommandVector<M> even = effectiveness.col(0).array() * thrust.coeff(0);
  CommandVector<M> odd = CommandVector<M>::Zero();
  for (int i = 1; i < N; ++i) {
    (i % 2 == 0 ? even : odd) += effectiveness.col(i).array() * thrust.coeff(i);
  }
  const CommandVector<M> sum = even + odd;
  as_vector(achieved) = sum;
  as_vector(unallocated) = as_vector(demand) - sum;
  for (int j = 0; j < M; ++j) {
    const int above = sanitized[j] > sum.coeff(j) + kSaturationTolerance ? 1 : 0;
    const int below = sanitized[j] < sum.coeff(j) - kSaturationTolerance ? 1 : 0;
    saturation[j] = static_cast<std::int8_t>(above - below);
  }
}

}  // namespace mixer
