// Fixed-size Eigen types of the mixing arithmetic: motor vectors (dim N) and command
// vectors (dim M), float32. Eigen turns their coefficient-wise operations into SIMD where
// the target has it (SSE, NEON) and into plain scalar loops where it has not (Cortex-M),
// with no heap. The API structs (tables, state, result) stay plain arrays; these map them.
#pragma once

#include <Eigen/Core>

#include "mixer/tables.hpp"

// Small hot helpers are forced inline: GCC's -O2 heuristics otherwise leave them as calls
// that pass their vectors through the stack.
#if defined(__GNUC__) || defined(__clang__)
#define MIXER_INLINE inline __attribute__((always_inline))
#else
#define MIXER_INLINE inline
#endif

namespace mixer {

template <int N>
using MotorVector = Eigen::Array<float, N, 1>;  // per motor, dim N

template <int M>
using CommandVector = Eigen::Array<float, M, 1>;  // per command axis, dim M

// Views of plain float arrays as fixed-size vectors (no copy).
template <int N>
Eigen::Map<const MotorVector<N>> as_vector(const float (&values)[N]) {
  return Eigen::Map<const MotorVector<N>>(values);
}

template <int N>
Eigen::Map<MotorVector<N>> as_vector(float (&values)[N]) {
  return Eigen::Map<MotorVector<N>>(values);
}

// min(0, v...) and max(0, v...) over dim N: four lanes at a time, then the remainder and
// the four lanes one by one (Eigen's minCoeff() reduces through memory at -O2).
template <int N>
MIXER_INLINE void min_max_with_zero(const MotorVector<N>& v, float& v_min, float& v_max) {
  constexpr int kBlocks = N / 4;
  float lo[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  float hi[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  if constexpr (kBlocks > 0) {
    Eigen::Array4f block_min = v.template segment<4>(0).min(0.0f);
    Eigen::Array4f block_max = v.template segment<4>(0).max(0.0f);
    for (int b = 1; b < kBlocks; ++b) {
      block_min = block_min.min(v.template segment<4>(4 * b));
      block_max = block_max.max(v.template segment<4>(4 * b));
    }
    for (int l = 0; l < 4; ++l) {
      lo[l] = block_min.coeff(l);
      hi[l] = block_max.coeff(l);
    }
  }
  for (int i = 4 * kBlocks; i < N; ++i) {
    const float c = v.coeff(i);
    lo[i % 4] = c < lo[i % 4] ? c : lo[i % 4];
    hi[i % 4] = c > hi[i % 4] ? c : hi[i % 4];
  }
  const float lo01 = lo[0] < lo[1] ? lo[0] : lo[1];
  const float lo23 = lo[2] < lo[3] ? lo[2] : lo[3];
  const float hi01 = hi[0] > hi[1] ? hi[0] : hi[1];
  const float hi23 = hi[2] > hi[3] ? hi[2] : hi[3];
  v_min = lo01 < lo23 ? lo01 : lo23;
  v_max = hi01 > hi23 ? hi01 : hi23;
}

}  // namespace mixer
