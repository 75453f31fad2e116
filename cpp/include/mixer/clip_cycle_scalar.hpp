// The register-only clip cycle without SIMD (a Cortex-M4F): Mixer::mix()'s fast path there
// for the common cycle (clip, thrust model factor f = 0 so thrust = y, no slew, valid dt),
// stopped motors included. One rolled pass over the motor pairs, each motor's x summed,
// clamped, stored, coded and multiplied into the feedback sums in registers. It must equal
// the portable cycle bit for bit: clip_mix (clip.hpp), stopped_to_zero (output_stage.hpp),
// the state and output stores, and finish_scalar (its codes and its even and odd partial
// sums, in its order). Its gain over the portable cycle on a Cortex-M (cycle.hpp): y is
// never written to the stack and read back. finish_rolled is the same section 5 for a
// Clip-only Mixer's rare cycles (cycle.hpp), in little flash. Empty with __SSE2__
// (clip_cycle_sse2.hpp is the fast path).
#pragma once

#if !defined(__SSE2__)

#include <cstdint>
#include <cstring>

#include "mixer/clip.hpp"
#include "mixer/feedback.hpp"
#include "mixer/finish_scalar.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/result.hpp"
#include "mixer/state.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// Section 5 for motor i, command y, thrust t, stopped or not (off): the outputs, the code
// (finish_scalar's: upper wins; stopped last) and the products added to partial (dim M).
template <int N, int M>
MIXER_INLINE void finish_motor(int i, float y, float t, bool off,
                               const float (&effectiveness_columns)[N][M],
                               const float (&bounds)[N][kClipBounds], MixResult<N, M>& result,
                               float (&partial)[M]) {
  result.outputs[i] = y;
  result.thrust[i] = t;
  // The code as a byte selected in turn after each compare (an int8 value cost a sign
  // extension per motor).
  std::uint8_t code = 0u;
  code = t <= bounds[i][2] ? static_cast<std::uint8_t>(kMotorLimitLower) : code;
  code = t >= bounds[i][3] ? static_cast<std::uint8_t>(kMotorLimitUpper) : code;
  code = off ? static_cast<std::uint8_t>(kMotorLimitStopped) : code;
  std::memcpy(&result.motor_limit[i], &code, 1);
  MIXER_UNROLL
  for (int j = 0; j < M; ++j) partial[j] += effectiveness_columns[i][j] * t;
}

// The partial sums start at -0, which adds to any product exactly (-0 + x = x, -0 + -0 =
// -0): the same floats as finish_scalar's first product, without peeling motors 0 and 1.
// odd stays +0 for N = 1, as effectiveness_times.
template <int N, int M>
MIXER_INLINE void start_partials(float (&even)[M], float (&odd)[M]) {
  MIXER_UNROLL
  for (int j = 0; j < M; ++j) {
    even[j] = -0.0f;
    odd[j] = N == 1 ? 0.0f : -0.0f;
  }
}

// allocation_feedback for axis j from the even and odd partial sums. sanitized and demand
// are read first: they may be result's achieved and unallocated (CycleArray, result.hpp).
template <int N, int M>
MIXER_INLINE void feedback_axis(int j, float even, float odd, const float (&sanitized)[M],
                                const float (&demand)[M], MixResult<N, M>& result) {
  const float s = sanitized[j];
  const float d = demand[j];
  const float sum = even + odd;
  result.achieved[j] = sum;
  result.unallocated[j] = d - sum;
  const bool above = s > sum + kSaturationTolerance;
  const bool below = s < sum - kSaturationTolerance;
  result.saturation[j] = static_cast<std::int8_t>(above ? 1 : (below ? -1 : 0));
}

// allocation_feedback from the partial sums (dim M): unrolled (kRolled false, the sums in
// registers) or rolled (a rare cycle: less flash).
template <bool kRolled, int N, int M>
MIXER_INLINE void finish_feedback(const float (&even)[M], const float (&odd)[M],
                                  const float (&sanitized)[M], const float (&demand)[M],
                                  MixResult<N, M>& result) {
  if constexpr (kRolled) {
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 1
#endif
    for (int j = 0; j < M; ++j) feedback_axis(j, even[j], odd[j], sanitized, demand, result);
  } else {
    MIXER_UNROLL
    for (int j = 0; j < M; ++j) feedback_axis(j, even[j], odd[j], sanitized, demand, result);
  }
}

// Motor i of the clip pass: y summed in table order (clip_mix), clamped (+0 if stopped),
// stored, then section 5 with thrust = y.
template <int N, int M>
MIXER_INLINE void clip_cycle_motor(int i, const float (&mix_columns)[M][N],
                                   const float (&effectiveness_columns)[N][M],
                                   const float (&bounds)[N][kClipBounds], const float (&d)[M],
                                   MixerState<N>& state, MixResult<N, M>& result,
                                   float (&partial)[M]) {
  const bool off = state.stopped[i];
  float sum = mix_columns[0][i] * d[0];
  MIXER_UNROLL
  for (int j = 1; j < M; ++j) sum += mix_columns[j][i] * d[j];
  const float y = off ? 0.0f : clamp_value(sum, bounds[i][0], bounds[i][1]);  // stopped: +0
  state.previous[i] = y;
  finish_motor(i, y, y, off, effectiveness_columns, bounds, result, partial);
}

// mix_columns: the mix by column (dim M x N), effectiveness_columns: the effectiveness by
// motor (dim N x M), bounds: lo, hi, at_lo, at_hi per motor (PreparedTables::clip_bounds);
// sanitized, demand: dim M, command units (sanitize.hpp). Writes state.previous,
// state.initialised and every field of result except flags.
template <int N, int M>
MIXER_INLINE void clip_cycle_scalar(const float (&mix_columns)[M][N],
                                    const float (&effectiveness_columns)[N][M],
                                    const float (&bounds)[N][kClipBounds],
                                    const float (&sanitized)[M], const float (&demand)[M],
                                    MixerState<N>& state, MixResult<N, M>& result) {
  float d[M];
  MIXER_UNROLL
  for (int j = 0; j < M; ++j) d[j] = demand[j];
  float even[M];
  float odd[M];
  start_partials<N>(even, odd);
  // A rolled loop over the motor pairs (the fully unrolled pass took 2.5 KB of flash for
  // about 60 fewer instructions per mix on eight motors), an odd last motor after it.
  // Four-axis tables with a multiple of four motors: two pairs a turn (half the loop's
  // pointer steps, within the flash target).
  constexpr int kStep = N % 4 == 0 && M <= 4 ? 4 : 2;
  for (int i = 0; i + kStep - 1 < N; i += kStep) {
    clip_cycle_motor(i, mix_columns, effectiveness_columns, bounds, d, state, result, even);
    clip_cycle_motor(i + 1, mix_columns, effectiveness_columns, bounds, d, state, result, odd);
    if constexpr (kStep == 4) {
      clip_cycle_motor(i + 2, mix_columns, effectiveness_columns, bounds, d, state, result, even);
      clip_cycle_motor(i + 3, mix_columns, effectiveness_columns, bounds, d, state, result, odd);
    }
  }
  if constexpr (N % 2 == 1) {
    clip_cycle_motor(N - 1, mix_columns, effectiveness_columns, bounds, d, state, result, even);
  }
  state.initialised = true;
  finish_feedback<false>(even, odd, sanitized, d, result);
}

// Section 5 of a rare cycle (Mixer::mix() took mix_general) in a Clip-only Mixer: the same
// rolled pass on commands y and their thrust (dim N), stopped motors' codes included.
template <int N, int M>
MIXER_INLINE void finish_rolled(const float (&effectiveness_columns)[N][M],
                                const float (&bounds)[N][kClipBounds], const float (&y)[N],
                                const float (&thrust)[N], const bool (&stopped)[N],
                                const float (&sanitized)[M], const float (&demand)[M],
                                MixResult<N, M>& result) {
  float even[M];
  float odd[M];
  start_partials<N>(even, odd);
  for (int i = 0; i + 1 < N; i += 2) {
    finish_motor(i, y[i], thrust[i], stopped[i], effectiveness_columns, bounds, result, even);
    finish_motor(i + 1, y[i + 1], thrust[i + 1], stopped[i + 1], effectiveness_columns, bounds,
                 result, odd);
  }
  if constexpr (N % 2 == 1) {
    finish_motor(N - 1, y[N - 1], thrust[N - 1], stopped[N - 1], effectiveness_columns, bounds,
                 result, even);
  }
  finish_feedback<true>(even, odd, sanitized, demand, result);
}

MIXER_FP_STRICT_END
}  // namespace mixer

#endif  // !__SSE2__
