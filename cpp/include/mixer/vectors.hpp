// Shared helpers of the mixing loops. The hot path works on plain float arrays of dim N
// (motors) and M (axes), with loops that GCC's -O2 vectorizer turns into SSE code and that
// stay plain scalar loops where the target has no SIMD (Cortex-M); a few steps that the
// vectorizer does badly (int32 -> int8 narrowing, broadcasts, lane reductions) have an SSE2
// version under __SSE2__ next to the portable loop, with the same arithmetic, so the
// results are the same floats either way. The Eigen aliases below map the API's plain
// arrays where Eigen is wanted (start-up code, tools).
#pragma once

#include <cstdint>
#include <cstring>

#include <Eigen/Core>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "mixer/fp_strict.hpp"
#include "mixer/tables.hpp"

// Small hot helpers are forced inline: GCC's -O2 heuristics otherwise leave them as calls
// that pass their vectors through the stack.
#if defined(__GNUC__) || defined(__clang__)
#define MIXER_INLINE inline __attribute__((always_inline))
#else
#define MIXER_INLINE inline
#endif

// The opposite, for a rare path behind a hot one (Mixer's general cycle): as a call of its
// own, its register saves and stack frame are not paid by the hot path.
#if defined(__GNUC__) || defined(__clang__)
#define MIXER_NOINLINE __attribute__((noinline))
#else
#define MIXER_NOINLINE
#endif

// Full unrolling of an outer loop over axes or motor pairs (at most 16 trips), before
// vectorization: the inner loops, vectorized, then form straight-line SSE code on
// registers, where GCC's -O2 otherwise keeps the outer loop and passes the vectors through
// the stack. (Not for the inner loops: unrolled first, those no longer vectorize at -O2.)
#if defined(__GNUC__) && !defined(__clang__)
#define MIXER_UNROLL _Pragma("GCC unroll 16")
#elif defined(__clang__)
#define MIXER_UNROLL _Pragma("unroll")
#else
#define MIXER_UNROLL
#endif

// Full unrolling of a loop where the target has no SIMD (a Cortex-M): straight-line code with
// the values in registers, where a loop of a few trips spends as many instructions on its
// counter and on stores and reloads as on the arithmetic. (On x86 such loops vectorize.)
#if defined(__SSE2__)
#define MIXER_UNROLL_SCALAR
#else
#define MIXER_UNROLL_SCALAR MIXER_UNROLL
#endif

// A step that runs several times per cycle (px4's desaturation): inlined where SSE2 makes
// each copy short, one out-of-line copy on a Cortex-M (seven inlined copies of its scalar
// loops would cost kilobytes of flash for a few call instructions saved).
#if defined(__SSE2__)
#define MIXER_INLINE_SIMD MIXER_INLINE
#else
#define MIXER_INLINE_SIMD MIXER_NOINLINE
#endif

// A step GCC inlines on a Cortex-M by itself but, called from two inlined copies of its
// caller, not on x86 (the closed form's point test: 40 instructions per mix): inlined there.
#if defined(__SSE2__)
#define MIXER_INLINE_ON_SIMD MIXER_INLINE
#else
#define MIXER_INLINE_ON_SIMD inline
#endif

MIXER_FP_STRICT_BEGIN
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

// out_i = code_i (each in [-128, 127]; the mixer's codes are -1..2), dim N. With SSE2, eight
// codes at a time with two saturating packs and one 8-byte store: GCC's -O2 vectorizer
// narrows int32 to int8 through a dozen shuffles, or byte by byte.
template <int N>
MIXER_INLINE void narrow_codes(const std::int32_t (&code)[N], std::int8_t (&out)[N]) {
  int i = 0;
#if defined(__SSE2__)
  for (; i + 8 <= N; i += 8) {
    const __m128i lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(code + i));
    const __m128i hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(code + i + 4));
    const __m128i words = _mm_packs_epi32(lo, hi);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + i), _mm_packs_epi16(words, words));
  }
  for (; i + 4 <= N; i += 4) {
    const __m128i lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(code + i));
    const __m128i words = _mm_packs_epi32(lo, lo);
    const std::int32_t bytes = _mm_cvtsi128_si32(_mm_packs_epi16(words, words));
    std::memcpy(out + i, &bytes, sizeof bytes);
  }
#endif
  for (; i < N; ++i) {
    out[i] = static_cast<std::int8_t>(code[i]);
  }
}

MIXER_FP_STRICT_END
}  // namespace mixer
