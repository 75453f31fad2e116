// Output stage (docs/mixer.md section 4): motor limits with idle as a thrust-space lower
// limit, thrust model inversion, slew limiting, stopped motors. Thrust model: thrust_curve.hpp
// (applied coefficient by coefficient with std::sqrt, exact to the float). Plain float arrays
// of dim N and loops over the motors, which GCC vectorizes at -O2 (clip.hpp).
#pragma once

#include <cstdint>
#include <cstring>

#include "mixer/clip.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/state.hpp"
#include "mixer/thrust_curve.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// A motor is "at a limit" (motor_limit +-1) within this distance, in normalized thrust
// (section 5): the desaturation arithmetic can leave an output an ulp inside its limit.
inline constexpr float kMotorLimitTolerance = 1e-6f;

// Limits of running motors, dim N, in thrust (lo, hi) and in commands (y_lo, y_hi).
// 16-byte aligned so that the vectorized loops load them whole.
template <int N>
struct MotorLimits {
  // lo: max(output_min, t_idle); a reversible rotor (output_min < 0): no idle
  alignas(16) float lo[N] = {};
  alignas(16) float hi[N] = {};    // output_max
  alignas(16) float y_lo[N] = {};  // command at lo (exactly y_idle where idle is the limit)
  alignas(16) float y_hi[N] = {};  // command at hi
  // at_lo: lo + kMotorLimitTolerance: thrust at or below it, motor_limit -1; at_hi: hi -
  // kMotorLimitTolerance: thrust at or above it, motor_limit +1
  alignas(16) float at_lo[N] = {};
  alignas(16) float at_hi[N] = {};
};

// output_min, output_max: dim N, normalized thrust; idle: y_idle; f: thrust model factor.
template <int N>
constexpr MotorLimits<N> make_motor_limits(const float (&output_min)[N],
                                           const float (&output_max)[N], float idle, float f) {
  static_assert(N >= 1 && N <= kMaxRotors, "rotor count must be in [1, 16]");
  const float t_idle = thrust_from_command(idle, f);  // section 4.2
  MotorLimits<N> limits{};
  for (int i = 0; i < N; ++i) {
    const bool idle_applies = output_min[i] >= 0.0f && t_idle > output_min[i];
    const float hi = output_max[i];
    const float lo = idle_applies ? t_idle : output_min[i];
    const float y_hi = command_from_thrust(hi, f);
    const float y_lo = idle_applies ? idle : command_from_thrust(lo, f);
    limits.hi[i] = hi;
    limits.lo[i] = lo < hi ? lo : hi;
    limits.y_hi[i] = y_hi;
    limits.y_lo[i] = y_lo < y_hi ? y_lo : y_hi;
    limits.at_lo[i] = limits.lo[i] + kMotorLimitTolerance;
    limits.at_hi[i] = hi - kMotorLimitTolerance;
  }
  return limits;
}

// Largest command change per cycle, command units; 0 = no limit (section 4.3).
inline float slew_step(float slew_rate, float dt) {
  return slew_rate > 0.0f && dt > 0.0f ? slew_rate * dt : 0.0f;
}

// Commands y for thrust x (x inside [lo, hi]) with f > 0, kept inside [y_lo, y_hi] against
// rounding. (f = 0 is the identity, and then y_lo, y_hi equal lo, hi exactly: the caller
// skips this pass.)
template <int N>
MIXER_INLINE void commands_from_thrust(float (&x)[N], const MotorLimits<N>& limits, float f) {
  for (int i = 0; i < N; ++i) {
    x[i] = clamp_value(command_from_thrust(x[i], f), limits.y_lo[i], limits.y_hi[i]);
  }
}

// Thrust t(y) of commands y (f > 0), dim N.
template <int N>
MIXER_INLINE void thrust_from_commands(const float (&y)[N], float f, float (&t)[N]) {
  for (int i = 0; i < N; ++i) {
    t[i] = thrust_from_command(y[i], f);
  }
}

// target moved at most `step` (> 0, command units) from `previous`, dim N. The test is on
// the move itself, so a move of exactly `step` lands on the target (clamping to
// previous +- step instead would round it an ulp off and report a limit that did not act).
template <int N>
MIXER_INLINE void slew_limit(float step, const float (&previous)[N], const float (&target)[N],
                             float (&y)[N]) {
  for (int i = 0; i < N; ++i) {
    const float move = target[i] - previous[i];
    y[i] = move > step ? previous[i] + step : (move < -step ? previous[i] - step : target[i]);
  }
}

// Commands of stopped motors set to exactly +0 (section 4.4), dim N.
template <int N>
MIXER_INLINE void stopped_to_zero(float (&y)[N], const bool (&stopped)[N]) {
  for (int i = 0; i < N; ++i) {
    y[i] = stopped[i] ? 0.0f : y[i];
  }
}

// Section 4.3 in place, for the rare cycle with slew limiting: y (dim N) moved at most `step`
// (> 0, command units) from state.previous; stopped (some motor is): those stay exactly 0.
// True if that changed some command. Forced inline: the caller's y must not reach a call, or
// the compiler no longer knows that nothing aliases it (and stops vectorizing its loops).
// target: scratch, dim N (the commands before the limit).
template <int N>
MIXER_INLINE bool slew_commands(float step, const MixerState<N>& state, bool stopped,
                                float (&y)[N], float (&target)[N]) {
  for (int i = 0; i < N; ++i) {
    target[i] = y[i];
  }
  slew_limit<N>(step, state.previous, target, y);
  if (stopped) {
    stopped_to_zero(y, state.stopped);
  }
  bool limited = false;
  for (int i = 0; i < N; ++i) {
    limited |= y[i] != target[i];
  }
  return limited;
}

// True if some motor is stopped: the N flags read as whole words (one test for up to eight
// motors instead of a byte loop), each word loaded straight into a register: copying the
// flags into a zeroed stack array first made a count that is not a multiple of 8 read back
// one word from several smaller stores (a failed store forwarding, on x86 ~10 cycles).
template <int N>
MIXER_INLINE bool any_stopped(const bool (&stopped)[N]) {
  std::uint64_t any = 0u;
  for (int i = 0; i + 8 <= N; i += 8) {
    std::uint64_t word = 0u;
    std::memcpy(&word, stopped + i, sizeof word);
    any |= word;
  }
  constexpr int kTail = N % 8;  // the last kTail flags: 4, 2 and 1 bytes
  if constexpr (kTail >= 4) {
    std::uint32_t word = 0u;
    std::memcpy(&word, stopped + (N - kTail), sizeof word);
    any |= word;
  }
  if constexpr (kTail % 4 >= 2) {
    std::uint16_t word = 0u;
    std::memcpy(&word, stopped + (N - kTail % 4), sizeof word);
    any |= word;
  }
  if constexpr (kTail % 2 == 1) {
    any |= stopped[N - 1] ? 1u : 0u;
  }
  return any != 0u;
}

// motor_limit codes of running motors from the thrust t their final commands make: +1 at
// hi, -1 at lo (+1 when they coincide), 0 between (dim N). Computed as 32-bit lanes (what
// the vectorized compares give), then narrowed to int8 by narrow_codes (vectors.hpp): a few
// wide stores instead of N byte stores. Stopped motors (+2) are marked by the
// caller.
template <int N>
MIXER_INLINE void motor_limit_codes(const float (&t)[N], const MotorLimits<N>& limits,
                                    std::int8_t (&motor_limit)[N]) {
#if defined(__SSE2__)
  if constexpr (N % 8 == 0) {
    // Eight motors per step straight from the compare masks (-1 or 0 per lane): lower and
    // not upper gives -1, minus upper adds +1, i.e. the loop below; then two saturating
    // packs and one 8-byte store, with no round trip of the codes through memory.
    for (int b = 0; b < N; b += 8) {
      __m128i codes[2];
      for (int h = 0; h < 2; ++h) {
        const int i = b + 4 * h;
        const __m128 ti = _mm_loadu_ps(t + i);
        const __m128i upper = _mm_castps_si128(_mm_cmpge_ps(ti, _mm_loadu_ps(limits.at_hi + i)));
        const __m128i lower = _mm_castps_si128(_mm_cmple_ps(ti, _mm_loadu_ps(limits.at_lo + i)));
        codes[h] = _mm_sub_epi32(_mm_andnot_si128(upper, lower), upper);
      }
      const __m128i words = _mm_packs_epi32(codes[0], codes[1]);
      _mm_storel_epi64(reinterpret_cast<__m128i*>(motor_limit + b),
                       _mm_packs_epi16(words, words));
    }
    return;
  }
#endif
  alignas(16) std::int32_t code[N];
  for (int i = 0; i < N; ++i) {
    const std::int32_t upper = t[i] >= limits.at_hi[i] ? 1 : 0;
    const std::int32_t lower = t[i] <= limits.at_lo[i] ? 1 : 0;
    code[i] = upper - lower + (upper & lower);
  }
  narrow_codes(code, motor_limit);
}

MIXER_FP_STRICT_END
}  // namespace mixer
