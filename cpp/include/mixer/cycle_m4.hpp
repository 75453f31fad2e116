// The general cycle's (cycle.hpp) command sanitizing and stopped motors (docs/mixer.md
// sections 2 and 4.4) on a Cortex-M4F, in Thumb-2: the same floats as sanitize_command and
// stopped_to_zero, in fewer instructions and cycles (each says how); elsewhere those two.
// Section 5 on that target: finish_m4.hpp (its MIXER_FINISH_M4 is the test for the target).
#pragma once

#include <cstdint>

#include "mixer/finish_m4.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/output_stage.hpp"
#include "mixer/sanitize.hpp"
#include "mixer/types.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

#if defined(MIXER_FINISH_M4)
// sanitize_command (section 2) on entry J (in x; t, a: scratch): inside its range (t = x with
// the sign bit off where lower is -1, one unsigned compare against the bits of 1.0f: finite,
// |x| <= 1, or 0 <= x <= 1 where lower is +0) x is its own sanitized value and demand. Else,
// out of line: non-finite -> +0 (kFlagInputInvalid), stored as sanitized; |x| > 1 -> sign |
// 1.0f, then a negative x where lower is +0 (t's sign) -> +0: clamp_value's floats.
#define MIXER_F4_AXIS(J)                                                                  \
  "ldr %[x], [%[cmd], #(4 * " #J ")]\n\tldr %[t], [%[low], #(4 * " #J ")]\n\t"            \
  "and %[t], %[t], #0x80000000\n\tbic %[t], %[x], %[t]\n\tcmp %[t], #0x3f800000\n\t"      \
  "bhi .Lf4x" #J "_%=\n\tstr %[x], [%[san], #(4 * " #J ")]\n\t"                           \
  "str %[x], [%[dem], #(4 * " #J ")]\n.Lf4b" #J "_%=:\n\t"
#define MIXER_F4_AXIS_SLOW(J)                                                             \
  ".Lf4x" #J "_%=:\n\tbic %[a], %[x], #0x80000000\n\tcmp %[a], #0x7f800000\n\t"          \
  "ittt hs\n\tmovhs %[x], #0\n\torrhs %[flg], %[flg], #%c[inv]\n\tmovhs %[a], #0\n\t"     \
  "str %[x], [%[san], #(4 * " #J ")]\n\tcmp %[a], #0x3f800000\n\titt hi\n\t"              \
  "andhi %[x], %[x], #0x80000000\n\torrhi %[x], %[x], #0x3f800000\n\t"                    \
  "bic %[x], %[x], %[t], asr #31\n\tstr %[x], [%[dem], #(4 * " #J ")]\n\tb .Lf4b" #J "_%=\n\t"
#endif

// sanitize_command for the general cycle (cycle.hpp); for four axes on a Cortex-M4F in
// Thumb-2: an entry in its range costs 8 instructions (GCC: some 17, its clamp a vcmp, a vmrs
// and an it-block per bound), the others run out of line (some 22, two branches taken): fewer
// on the firmware's vectors (68 % with an entry out of range), more if all four are outside.
// lower: -1 or +0 (AxisIndex). kCompact (a clip-only Mixer, whose common cycle is
// clip_cycle_m4.hpp): the portable code, which is smaller, in its rare cycle.
template <bool kCompact, int M>
MIXER_INLINE std::uint32_t sanitize_general(const float (&command)[M], const float (&lower)[M],
                                            float (&sanitized)[M], float (&demand)[M]) {
#if defined(MIXER_FINISH_M4)
  if constexpr (M == 4 && !kCompact) {
    std::uint32_t flags = 0u;
    std::uint32_t x, t, a;
    __asm volatile(MIXER_F4_AXIS(0) MIXER_F4_AXIS(1) MIXER_F4_AXIS(2) MIXER_F4_AXIS(3)
                   "b .Lf4xe_%=\n\t" MIXER_F4_AXIS_SLOW(0) MIXER_F4_AXIS_SLOW(1)
                   MIXER_F4_AXIS_SLOW(2) MIXER_F4_AXIS_SLOW(3) ".Lf4xe_%=:\n\t"
                   : [flg] "+r"(flags), [x] "=&r"(x), [t] "=&r"(t), [a] "=&r"(a)
                   : [cmd] "r"(command), [low] "r"(lower), [san] "r"(sanitized),
                     [dem] "r"(demand), [inv] "i"(kFlagInputInvalid)
                   : "cc", "memory");
    return flags;
  }
#endif
  return sanitize_command(command, lower, sanitized, demand);
}

// stopped_to_zero (output_stage.hpp) for the general cycle; on a Cortex-M4F with N % 4 == 0,
// four flags per word load (bytes 0 or 1; none set: one branch) and a tst and a conditional
// +0 store per motor (GCC's byte loop: some 7 instructions and a taken branch per motor).
// kCompact: as sanitize_general's.
template <bool kCompact, int N>
MIXER_INLINE void stopped_to_zero_general(float (&y)[N], const bool (&stopped)[N]) {
#if defined(MIXER_FINISH_M4)
  if constexpr (N % 4 == 0 && !kCompact) {
    for (int b = 0; b < N; b += 4) {
      std::uint32_t word = 0u;
      __builtin_memcpy(&word, stopped + b, sizeof word);
      __asm volatile("cmp %[w], #0\n\tbeq 1f\n\t"
                     "tst %[w], #0x1\n\tit ne\n\tstrne %[z], [%[y]]\n\t"
                     "tst %[w], #0x100\n\tit ne\n\tstrne %[z], [%[y], #4]\n\t"
                     "tst %[w], #0x10000\n\tit ne\n\tstrne %[z], [%[y], #8]\n\t"
                     "tst %[w], #0x1000000\n\tit ne\n\tstrne %[z], [%[y], #12]\n1:\n\t"
                     :
                     : [w] "r"(word), [z] "r"(0u), [y] "r"(y + b)
                     : "cc", "memory");
    }
    return;
  }
#endif
  stopped_to_zero(y, stopped);
}

MIXER_FP_STRICT_END
}  // namespace mixer
