// Command sanitizing, before anything else (docs/mixer.md section 2): a non-finite entry
// becomes 0 and sets kFlagInputInvalid; then each entry is clamped to its range, thrust
// [0, 1] and the others [-1, 1]. The clamped vector is the demand d.
#pragma once

#include <cstdint>
#include <cstring>

#include "mixer/clip.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/tables.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

#if defined(__SSE2__)
// The lanes of a command's bits (dim 4) whose exponent is all ones: its non-finite entries.
MIXER_INLINE __m128i non_finite_lanes(__m128i bits) {
  const __m128i exponent = _mm_set1_epi32(0x7f800000);
  return _mm_cmpeq_epi32(_mm_and_si128(bits, exponent), exponent);
}

// s clamped to its ranges [lower, 1], max then min (the demand of a clean command).
MIXER_INLINE __m128 clamp_to_range(__m128 s, const float (&lower)[4]) {
  return _mm_min_ps(_mm_max_ps(s, _mm_loadu_ps(lower)), _mm_set1_ps(1.0f));
}
#endif

// command, sanitized, demand: dim M, command units; lower: dim M, range lower ends (-1 or 0).
// sanitized keeps out-of-range values (saturation feedback needs them, section 5).
template <int M>
MIXER_INLINE std::uint32_t sanitize_command(const float (&command)[M], const float (&lower)[M],
                                            float (&sanitized)[M], float (&demand)[M]) {
  static_assert(M >= 1 && M <= kMaxAxes, "axis count must be in [1, 6]");
#if defined(__SSE2__)
  if constexpr (M == 4) {
    // The loop below on one SSE register: the same bit test and the same max-then-min
    // clamp (maxps and minps are exactly `a > b ? a : b` and `a < b ? a : b`), with the
    // flag from one movmskps (GCC's vectorized loop ORs the lanes with shifts and uses a
    // compare-and-blend for the min).
    const __m128i bits = _mm_loadu_si128(reinterpret_cast<const __m128i*>(command));
    const __m128i non_finite = non_finite_lanes(bits);
    const __m128 clean = _mm_castsi128_ps(_mm_andnot_si128(non_finite, bits));
    _mm_storeu_ps(sanitized, clean);
    _mm_storeu_ps(demand, clamp_to_range(clean, lower));
    return _mm_movemask_ps(_mm_castsi128_ps(non_finite)) != 0 ? kFlagInputInvalid : 0u;
  }
#endif
  std::uint32_t invalid = 0u;
  MIXER_UNROLL_SCALAR
  for (int j = 0; j < M; ++j) {
    // On the bit pattern, branch-free: a non-finite entry (exponent all ones) becomes +0.
    std::uint32_t bits = 0u;
    std::memcpy(&bits, &command[j], sizeof bits);
    // The exponent plus one unit of it reaches bit 31 only when all ones: that bit, spread
    // over the word (all ones iff non-finite), is a mask with no compare (a compare, or a
    // 0/1 value, made GCC lay the general cycle out with branches or a clz on a Cortex-M).
    const std::uint32_t carry = ((bits & 0x7f800000u) + 0x00800000u) >> 31;
    const std::uint32_t non_finite = 0u - carry;
    bits &= ~non_finite;
    std::memcpy(&sanitized[j], &bits, sizeof bits);
    invalid |= non_finite;
    demand[j] = clamp_value(sanitized[j], lower[j], 1.0f);
  }
  return invalid != 0u ? kFlagInputInvalid : 0u;
}

MIXER_FP_STRICT_END
}  // namespace mixer
