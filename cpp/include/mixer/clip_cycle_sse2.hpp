// The register-only clip cycle (SSE2): Mixer::mix()'s fast path for the common cycle (clip,
// thrust model factor f = 0 so thrust = y, no slew, no stopped motor, valid dt, a finite
// command), M == 4 and any N (padded to a multiple of 4 with inert motors, padding.hpp). It
// must equal the portable cycle bit for bit: sanitize_command (sanitize.hpp), clip_mix
// (clip.hpp), the state and output stores, motor_limit_codes (output_stage.hpp) and
// allocation_feedback (feedback.hpp), each with the arithmetic of its portable loop in the
// same order per element.
// Its gain is that y stays in registers from the clamp to the last store, where the portable
// path writes y to the stack and reloads it for every step. Empty without __SSE2__: the
// portable cycle is then the only one (mix.hpp chooses).
#pragma once

#if defined(__SSE2__)

#include <emmintrin.h>

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "mixer/feedback.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/output_stage.hpp"
#include "mixer/result.hpp"
#include "mixer/sanitize.hpp"
#include "mixer/state.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// The first `count` (0..4) lanes of v to dst: a rotor count that is not a multiple of 4
// ends in a partial block, whose padding lanes must not be stored.
MIXER_INLINE void store_lanes(float* dst, __m128 v, int count) {
  if (count == 4) {
    _mm_storeu_ps(dst, v);
  } else {
    alignas(16) float lanes[4];
    _mm_store_ps(lanes, v);
    std::memcpy(dst, lanes, sizeof(float) * static_cast<unsigned>(count));
  }
}

// v's lane `lane` in every lane: pshufd, one instruction (shufps, destructive without AVX,
// takes a register copy first). Bit moves only: the same floats.
template <int kLane>
MIXER_INLINE __m128 broadcast_lane(__m128 v) {
  constexpr int kPick = kLane * 0x55;
  return _mm_castsi128_ps(_mm_shuffle_epi32(_mm_castps_si128(v), kPick));
}

// True if every entry of command (dim 4) is finite (sanitize_command's bit test): the
// cycle below takes only those, so that the command is its own sanitized command and the
// demand needs no mask; a non-finite entry (rare) goes through the portable cycle.
MIXER_INLINE bool finite_command(const float (&command)[4]) {
  const __m128i bits = _mm_loadu_si128(reinterpret_cast<const __m128i*>(command));
  return _mm_movemask_ps(_mm_castsi128_ps(non_finite_lanes(bits))) == 0;
}

// dt finite and >= 0 (-0 included), on its bits: two integer compares, the first enough for
// any dt > 0 (is_finite and a float compare took seven instructions).
MIXER_INLINE bool valid_step_sse2(float dt) {
  std::uint32_t bits = 0u;
  std::memcpy(&bits, &dt, sizeof bits);
  return bits < 0x7f800000u || bits == 0x80000000u;
}

// MixResult's codes as they lie in it: saturation (4 bytes: `sat`), then motor_limit and its
// padding up to flags (4 bytes a block of P: `codes`), one int32 lane each; narrowed by
// saturating packs (-1, 0 and +1 stay) and stored 16 bytes at a time. With 5 to 8 rotors the
// 16-byte store covers flags too: the caller writes flags after it. Straight-line code (no
// loop, no branch on a block count at run time): the inliner's size estimate of mix() stays
// small enough for it to be inlined into a caller's loop.
template <int N, int kBlocks>
MIXER_INLINE void store_codes(__m128i sat, const __m128i (&codes)[kBlocks],
                              MixResult<N, 4>& result) {
  using R = MixResult<N, 4>;
  static_assert(offsetof(R, motor_limit) == offsetof(R, saturation) + 4 &&
                    offsetof(R, flags) == offsetof(R, saturation) + 4 + 4 * kBlocks,
                "the codes fill saturation, motor_limit and its padding up to flags");
  auto* const out = reinterpret_cast<unsigned char*>(&result) + offsetof(R, saturation);
  const __m128i first = _mm_packs_epi32(sat, codes[0]);
  if constexpr (kBlocks == 1) {
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out), _mm_packs_epi16(first, first));
  } else {
    const __m128i second = _mm_packs_epi32(codes[1], codes[kBlocks > 2 ? 2 : 1]);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_packs_epi16(first, second));
  }
  if constexpr (kBlocks == 4) {
    const __m128i last = _mm_packs_epi32(codes[kBlocks - 1], codes[kBlocks - 1]);
    const std::int32_t word = _mm_cvtsi128_si32(_mm_packs_epi16(last, last));
    std::memcpy(out + 16, &word, sizeof word);
  }
}

// motor_limit_codes (its SSE2 form) of block y at motor i: -1 at lo, +1 at hi (+1 when
// both), as int32 lanes.
template <int P>
MIXER_INLINE __m128i motor_codes(__m128 y, const MotorLimits<P>& limits, int i) {
  const __m128i upper = _mm_castps_si128(_mm_cmpge_ps(y, _mm_load_ps(limits.at_hi + i)));
  const __m128i at_lo = _mm_castps_si128(_mm_cmple_ps(y, _mm_load_ps(limits.at_lo + i)));
  return _mm_sub_epi32(_mm_andnot_si128(upper, at_lo), upper);
}

// kSaturationTolerance and its negation (x - t is x + -t, exactly), four lanes each. GCC
// builds a uniform constant vector with a scalar load and a shuffle (two instructions each
// time); read through a pointer it cannot see into (an empty asm, hoisted out of a caller's
// loop), each is the memory operand of its add.
alignas(16) inline constexpr float kTolerances[8] = {
    kSaturationTolerance,  kSaturationTolerance,  kSaturationTolerance,  kSaturationTolerance,
    -kSaturationTolerance, -kSaturationTolerance, -kSaturationTolerance, -kSaturationTolerance};

MIXER_INLINE const float* tolerances() {
  const float* p = kTolerances;
#if defined(__GNUC__)
  __asm__("" : "+r"(p));
#endif
  return p;
}

// mix_columns: the mix by column (dim 4 x P), effectiveness_columns: the effectiveness by
// column (dim P x 4), limits: thrust = command limits (f = 0); all 16-byte aligned (aligned
// loads). P: N rounded up to a multiple of 4, the P - N padding motors inert (padding.hpp:
// mix 0, limits 0, effectiveness -0 so that their products add nothing, -0 included).
// command: dim 4, command units, every entry finite (finite_command), so that it is its own
// sanitized command (sanitize_command); lower: the range lower ends (AxisIndex::lower);
// config_flags: PreparedTables::config_flags. Writes state.previous, state.initialised and
// every field of result (dim N).
template <int N, int P = N>
MIXER_INLINE void clip_cycle_sse2(const float (&mix_columns)[4][P],
                                  const float (&effectiveness_columns)[P][4],
                                  const MotorLimits<P>& limits, const float (&command)[4],
                                  const float (&lower)[4], std::uint32_t config_flags,
                                  MixerState<N>& state, MixResult<N, 4>& result) {
  static_assert(P >= N && P % 4 == 0 && P - N < 4, "P: N rounded up to a multiple of 4");
  constexpr int kBlocks = P / 4;
  // sanitize_command's clamp of the finite command s (sanitize.hpp: the same function).
  const __m128 s = _mm_loadu_ps(command);
  const __m128 d = clamp_to_range(s, lower);
  const __m128 d0 = broadcast_lane<0>(d);
  const __m128 d1 = broadcast_lane<1>(d);
  const __m128 d2 = broadcast_lane<2>(d);
  const __m128 d3 = broadcast_lane<3>(d);
  // allocation_feedback's products in the same pass (no y kept for a second one: no spill
  // up to 16 rotors): effectiveness_times' even and odd partial sums in its order.
  // A padding motor's product is -0 and x + -0 is x: its product is left out (the odd sum
  // of N = 1, no product at all, is +0 as effectiveness_times' is).
  __m128 even = _mm_setzero_ps();
  __m128 odd = _mm_setzero_ps();
  __m128i codes[kBlocks];
  MIXER_UNROLL  // unrolled, the sums and codes stay in registers (a loop spills them)
  for (int b = 0; b < kBlocks; ++b) {
    const int i = 4 * b;
    // clip_mix: the sum over the axes in table order, then max-then-min (maxps/minps are
    // exactly clamp_value's `a > b ? a : b` and `a < b ? a : b`, NaN -> lo included).
    __m128 sum = _mm_mul_ps(_mm_load_ps(mix_columns[0] + i), d0);
    sum = _mm_add_ps(sum, _mm_mul_ps(_mm_load_ps(mix_columns[1] + i), d1));
    sum = _mm_add_ps(sum, _mm_mul_ps(_mm_load_ps(mix_columns[2] + i), d2));
    sum = _mm_add_ps(sum, _mm_mul_ps(_mm_load_ps(mix_columns[3] + i), d3));
    const __m128 y =
        _mm_min_ps(_mm_max_ps(sum, _mm_load_ps(limits.lo + i)), _mm_load_ps(limits.hi + i));
    const int lanes = N - i < 4 ? N - i : 4;
    store_lanes(state.previous + i, y, lanes);
    store_lanes(result.outputs + i, y, lanes);
    store_lanes(result.thrust + i, y, lanes);
    const __m128 p0 = _mm_mul_ps(_mm_load_ps(effectiveness_columns[i]), broadcast_lane<0>(y));
    even = b == 0 ? p0 : _mm_add_ps(even, p0);
    if (i + 1 < N) {
      const __m128 p1 =
          _mm_mul_ps(_mm_load_ps(effectiveness_columns[i + 1]), broadcast_lane<1>(y));
      odd = b == 0 ? p1 : _mm_add_ps(odd, p1);
    }
    if (i + 2 < N) {
      even = _mm_add_ps(
          even, _mm_mul_ps(_mm_load_ps(effectiveness_columns[i + 2]), broadcast_lane<2>(y)));
    }
    if (i + 3 < N) {
      odd = _mm_add_ps(
          odd, _mm_mul_ps(_mm_load_ps(effectiveness_columns[i + 3]), broadcast_lane<3>(y)));
    }
    codes[b] = motor_codes(y, limits, i);
  }
  state.initialised = true;
  const __m128 achieved = _mm_add_ps(even, odd);
  _mm_storeu_ps(result.achieved, achieved);
  _mm_storeu_ps(result.unallocated, _mm_sub_ps(d, achieved));
  const float* const tol = tolerances();
  const __m128 up = _mm_add_ps(achieved, _mm_load_ps(tol));
  const __m128 down = _mm_add_ps(achieved, _mm_load_ps(tol + 4));
  const __m128i above = _mm_castps_si128(_mm_cmpgt_ps(s, up));
  const __m128i below = _mm_castps_si128(_mm_cmplt_ps(s, down));
  store_codes(_mm_sub_epi32(below, above), codes, result);  // masks are -1: above - below
  result.flags = config_flags;  // after store_codes, whose last store may cover it
}

MIXER_FP_STRICT_END
}  // namespace mixer

#endif  // __SSE2__
