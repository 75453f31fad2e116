// The general cycle's (cycle.hpp) command sanitizing and stopped motors (docs/mixer.md
// sections 2 and 4.4), and px4's column adds (section 3), on a Cortex-M4F, in Thumb-2: the
// same floats as sanitize_command, stopped_to_zero and the portable loops, in fewer
// instructions and cycles (each says how); elsewhere those.
// Section 5 on that target: finish_m4.hpp (its MIXER_FINISH_M4 is the test for the target).
#pragma once

#include <cstdint>

#include "mixer/finish_m4.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/output_stage.hpp"
#include "mixer/sanitize.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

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

// px4's scalar path (px4_scalar.hpp): x = 0, and x += k v (the products first, then the sums:
// the portable loop's floats). On a Cortex-M4F for 8 motors x is in memory (px4_mix_scalar's
// out: kPx4XInMemory) and v and x come in by one vldm each and x goes back by one vstm: 19
// instructions (GCC: 24 with x in registers, 40 from memory).
template <int N>
inline constexpr bool kPx4XInMemory =
#if defined(MIXER_FINISH_M4)
    N == 8;
#else
    false;
#endif
#define MIXER_PX4_ADD(I, S) \
  "vmul.f32 s" #S ", s" #S ", %[k]\n\tvadd.f32 s" #I ", s" #I ", s" #S "\n\t"
template <int N>
MIXER_INLINE void zero_x(float (&x)[N]) {
#if defined(MIXER_FINISH_M4)
  if constexpr (kPx4XInMemory<N>) {
    std::uint32_t zero;  // +0.0f by 16-bit integer stores (GCC: a vstr each, twice the flash)
    __asm("movs %[z], #0\n\tstr %[z], [%[x]]\n\tstr %[z], [%[x], #4]\n\t"
          "str %[z], [%[x], #8]\n\tstr %[z], [%[x], #12]\n\tstr %[z], [%[x], #16]\n\t"
          "str %[z], [%[x], #20]\n\tstr %[z], [%[x], #24]\n\tstr %[z], [%[x], #28]"
          : "=m"(x), [z] "=&l"(zero)
          : [x] "l"(x)
          : "cc");
    return;
  }
#endif
  MIXER_UNROLL
  for (int i = 0; i < N; ++i) {
    x[i] = 0.0f;
  }
}
template <int N>
MIXER_INLINE void add_column(float (&x)[N], const float (&v)[N], float k) {
#if defined(MIXER_FINISH_M4)
  if constexpr (kPx4XInMemory<N>) {
    __asm("vldmia %[x], {s0-s7}\n\tvldmia %[v], {s8-s15}\n\t" MIXER_PX4_ADD(0, 8)
          MIXER_PX4_ADD(1, 9) MIXER_PX4_ADD(2, 10) MIXER_PX4_ADD(3, 11) MIXER_PX4_ADD(4, 12)
          MIXER_PX4_ADD(5, 13) MIXER_PX4_ADD(6, 14) MIXER_PX4_ADD(7, 15)
          "vstmia %[x], {s0-s7}\n\t"
          : "+m"(x)
          : [x] "r"(x), [v] "r"(v), [k] "t"(k), "m"(v)
          : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", "s12",
            "s13", "s14", "s15");
    return;
  }
#endif
  MIXER_UNROLL
  for (int i = 0; i < N; ++i) {
    x[i] += k * v[i];
  }
}
#undef MIXER_PX4_ADD

MIXER_FP_STRICT_END
}  // namespace mixer
