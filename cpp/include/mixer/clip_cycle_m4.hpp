// The clip cycle of a Cortex-M4F in Thumb-2 and FPv4 instructions: Mixer::mix()'s fast path
// there for four-axis tables of 4 or 8 rotors (plain_clip, every lo >= +0, at_lo < at_hi;
// prepare_clip_words checks that once per config). It must equal clip_cycle_scalar.hpp
// (and so the host) bit for bit: the same floats in the same order; the gains are what GCC
// does not emit from C++ (products by vmul then vadd, not vmla: clip_cycle_m4_asm.hpp
// says why). With lo >= +0 every bound is a positive float,
// whose order is its bits' order as integers, and a negative sum (-0 included) is a negative
// integer: the clamp and the codes are integer compares, and a running motor strictly
// inside its limits costs a shift, two compares and three branches not taken (a command
// entry inside its range an and, a compare and one), the rest out of line. Rows are loaded
// with vldm and ldm, the outputs stored four or eight at a time (vstm), the codes one word
// per four motors (a stopped motor: y = +0, code 2), stored with the saturation codes and
// the flags by one stm. sanitize_command, clamp_value and allocation_feedback are the C++
// they equal (sanitize.hpp, clip.hpp, feedback.hpp). The instructions: clip_cycle_m4_asm.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "mixer/feedback.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/output_stage.hpp"
#include "mixer/result.hpp"
#include "mixer/state.hpp"

#if defined(__GNUC__) && defined(__thumb2__) && defined(__ARM_FP) && (__ARM_FP & 4) && \
    !defined(MIXER_PORTABLE_ONLY)
#define MIXER_CLIP_M4 1
#include "mixer/clip_cycle_m4_asm.hpp"
#endif

MIXER_FP_STRICT_BEGIN
namespace mixer {

// The words the cycle reads, in its order: a mask per command axis (M = 4; all ones where
// the range starts at 0, thrust, else 0x7fffffff: clip_cycle_m4_asm.hpp), the config's
// flags (loaded with the masks, one ldm, into lr: the result's flags), then per motor
// its mix row, effectiveness row and lo, hi, at_lo, at_hi (float bits), then
// kSaturationTolerance.
template <int N>
inline constexpr int kClipWords = 5 + 12 * N + 1;

template <int N, int M>
inline constexpr bool kClipM4 = M == 4 && (N == 4 || N == 8);

// What PreparedTables holds for it (on: the check of prepare_clip_words held, and the config
// is plain_clip); nothing where this cycle is not compiled.
template <int N>
struct ClipWords {
  alignas(8) std::uint32_t words[kClipWords<N>] = {};
  bool on = false;
};
struct NoClipWords {};
#if defined(MIXER_CLIP_M4)
template <int N, int M>
using ClipWordsFor = std::conditional_t<kClipM4<N, M>, ClipWords<N>, NoClipWords>;
#else
template <int N, int M>
using ClipWordsFor = NoClipWords;
#endif

// Fills `words` (kClipWords<N>); true if the integer compares equal the float ones for these
// limits (every lo >= +0: sign bit clear; at_lo < at_hi, so no motor is at both limits) and
// every motor's sum is finite (a stopped motor's y = sum - sum).
template <int N, int M>
constexpr bool prepare_clip_words(const float (&mix_columns)[M][N],
                                  const float (&effectiveness_columns)[N][M],
                                  const MotorLimits<N>& limits, const float (&lower)[M],
                                  std::uint32_t config_flags,
                                  std::uint32_t (&words)[kClipWords<N>]) {
  bool ok = M == 4;
  for (int j = 0; j < 4 && j < M; ++j) words[j] = lower[j] == 0.0f ? 0xffffffffu : 0x7fffffffu;
  words[4] = config_flags;
  for (int i = 0; i < N && M == 4; ++i) {
    std::uint32_t* w = words + 5 + 12 * i;
    for (int j = 0; j < 4; ++j) {
      w[j] = __builtin_bit_cast(std::uint32_t, mix_columns[j][i]);
      w[4 + j] = __builtin_bit_cast(std::uint32_t, effectiveness_columns[i][j]);
    }
    w[8] = __builtin_bit_cast(std::uint32_t, limits.lo[i]);
    w[9] = __builtin_bit_cast(std::uint32_t, limits.hi[i]);
    w[10] = __builtin_bit_cast(std::uint32_t, limits.at_lo[i]);
    w[11] = __builtin_bit_cast(std::uint32_t, limits.at_hi[i]);
    ok = ok && (w[8] >> 31) == 0u && limits.at_lo[i] < limits.at_hi[i];
    // |mix| < 2^100: a sum of four products by a demand in [-1, 1] is finite (sum - sum = +0)
    for (int j = 0; j < 4; ++j) ok = ok && (w[j] & 0x7fffffffu) < 0x71800000u;
  }
  words[5 + 12 * N] = __builtin_bit_cast(std::uint32_t, kSaturationTolerance);
  return ok;
}

#if defined(MIXER_CLIP_M4)
// dt finite and >= 0 (-0 included): one unsigned compare for the common dt > 0.
// (The move as an instruction: GCC 12 passed the bits through the stack.)
MIXER_INLINE bool valid_step(float dt) {
  std::uint32_t bits;
  __asm("vmov %0, %1" : "=r"(bits) : "t"(dt));
  return bits < 0x7f800000u || bits == 0x80000000u;
}

// words: prepare_clip_words' (its check true, given the config's flags); command: dim 4, any
// value. Writes state.previous, state.initialised and every field of result (the flags with
// the codes: one stm).
template <int N>
MIXER_INLINE void clip_cycle_m4(const std::uint32_t (&words)[kClipWords<N>],
                                const float (&command)[4], MixerState<N>& state,
                                MixResult<N, 4>& result) {
  using R = MixResult<N, 4>;
  static_assert(offsetof(R, outputs) == 0 && offsetof(MixerState<N>, previous) == 0);
  static_assert(offsetof(R, unallocated) == offsetof(R, achieved) + 16);
  static_assert(offsetof(R, saturation) == offsetof(R, achieved) + 32);
  static_assert(offsetof(R, thrust) == 4 * N && offsetof(R, achieved) == 8 * N);
  static_assert(offsetof(R, motor_limit) == offsetof(R, saturation) + 4);
  static_assert(offsetof(R, flags) == offsetof(R, motor_limit) + N);
  const std::uint32_t* rec = words;
  const float* cmd = command;
  R* res = &result;  // stepped by the stores: outputs, thrust, achieved + unallocated, codes
  register std::uint32_t flags asm("lr");  // the head's ldm and the last stm name it
#define MIXER_M4_OPERANDS                                                                 \
  : [rec] "+r"(rec), [flg] "=&r"(flags), [cmd] "+r"(cmd), [res] "+r"(res)                  \
  : [st] "r"(&state), [so0] "i"(offsetof(MixerState<N>, stopped)),                         \
    [so1] "i"(offsetof(MixerState<N>, stopped) + 4)                                        \
  : "r4", "r5", "r6", "r8", "r9", "r10", "r11", "r12", "cc", "memory", "s0", "s1", "s2",  \
    "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15",   \
    "s16", "s17", "s18", "s19", "s20", "s21", "s22", "s23", "s24", "s25", "s26", "s27",   \
    "s28", "s29", "s30", "s31"
  if constexpr (N == 4) {
    __asm volatile(MIXER_M4_HEAD MIXER_M4_GROUP("r5", 24, 25, 26, 27, MIXER_M4_FIRST, "so0")
                   "vstmia %[st], {s24-s27}\n\tvstmia %[res]!, {s24-s27}\n\t"
                   "vstmia %[res]!, {s24-s27}\n\t" MIXER_M4_TAIL MIXER_M4_COLD
                   MIXER_M4_GROUP_LIMITS("r5", 24, 25, 26, 27) MIXER_M4_END("r4, r5, lr")
                   MIXER_M4_OPERANDS);
  } else {
    __asm volatile(MIXER_M4_HEAD MIXER_M4_GROUP("r5", 24, 25, 26, 27, MIXER_M4_FIRST, "so0")
                   MIXER_M4_GROUP("r6", 28, 29, 30, 31, MIXER_M4_ADD, "so1")
                   "vstmia %[st], {s24-s31}\n\tvstmia %[res]!, {s24-s31}\n\t"
                   "vstmia %[res]!, {s24-s31}\n\t" MIXER_M4_TAIL MIXER_M4_COLD
                   MIXER_M4_GROUP_LIMITS("r5", 24, 25, 26, 27)
                   MIXER_M4_GROUP_LIMITS("r6", 28, 29, 30, 31) MIXER_M4_END("r4, r5, r6, lr")
                   MIXER_M4_OPERANDS);
  }
#undef MIXER_M4_OPERANDS
  state.initialised = true;
}
#endif

MIXER_FP_STRICT_END
}  // namespace mixer
