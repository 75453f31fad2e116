// Section 5 of a cycle (docs/mixer.md) for a target without SSE2 (a Cortex-M4F), in one
// fully unrolled pass over the motors: the general cycle's finish there (cycle.hpp). It
// must equal the portable steps bit for bit: the code of motor_limit_codes, and the
// products of effectiveness_times added in its order (even and odd motors in two partial
// sums, joined at the end), then allocation_feedback's comparisons. Its gain is that each
// motor's thrust is loaded once and the partial sums stay in registers: the portable steps
// run five loops over stored arrays (tests/test_cpp_fast_paths.py compares the two builds).
#pragma once

#include <cstdint>

#include "mixer/clip.hpp"
#include "mixer/feedback.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/result.hpp"
#include "mixer/state.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// Per motor: lo, hi (normalized thrust limits), at_lo, at_hi (motor_limit thresholds),
// packed so that a motor's four are adjacent (PreparedTables::clip_bounds).
inline constexpr int kClipBounds = 4;

// Section 5 in one unrolled pass, for commands y and their thrust (dim N; the same array
// when f = 0): the outputs, motor_limit codes (motor_limit_codes: upper - lower + (upper &
// lower), i.e. upper wins; at_lo, at_hi from bounds) and allocation_feedback, with the
// products of effectiveness_times added in its order (even and odd motors in two partial
// sums, joined at the end). Stopped motors' codes are the caller's.
template <int N, int M>
MIXER_INLINE void finish_scalar(const float (&effectiveness_columns)[N][M],
                                const float (&bounds)[N][kClipBounds], const float (&y)[N],
                                const float (&thrust)[N], const float (&sanitized)[M],
                                const float (&demand)[M], MixResult<N, M>& result) {
  float even[M] = {};
  float odd[M] = {};
  MIXER_UNROLL
  for (int i = 0; i < N; ++i) {
    const float t = thrust[i];
    result.outputs[i] = y[i];
    result.thrust[i] = t;
    const bool upper = t >= bounds[i][3];
    const bool lower = t <= bounds[i][2];
    result.motor_limit[i] = upper ? kMotorLimitUpper : (lower ? kMotorLimitLower : kMotorLimitNone);
    MIXER_UNROLL
    for (int j = 0; j < M; ++j) {
      const float product = effectiveness_columns[i][j] * t;
      if (i % 2 == 0) {
        even[j] = i < 2 ? product : even[j] + product;
      } else {
        odd[j] = i < 2 ? product : odd[j] + product;
      }
    }
  }
  MIXER_UNROLL
  for (int j = 0; j < M; ++j) {  // sanitized, demand read first: CycleArray (result.hpp)
    const float s = sanitized[j];
    const float d = demand[j];
    const float sum = even[j] + odd[j];  // odd = +0 for N = 1, as effectiveness_times
    result.achieved[j] = sum;
    result.unallocated[j] = d - sum;
    const bool above = s > sum + kSaturationTolerance;
    const bool below = s < sum - kSaturationTolerance;
    result.saturation[j] = static_cast<std::int8_t>(above ? 1 : (below ? -1 : 0));
  }
}

MIXER_FP_STRICT_END
}  // namespace mixer
