// Section 5 of a cycle (docs/mixer.md) on a Cortex-M4F for four axes and 4 or 8 rotors, in
// Thumb-2 and FPv4 instructions: the general cycle's finish there (px4's, px4-ca's and
// prioritized's cycles; a clip-only image's rare ones stay rolled: cycle.hpp). It must equal
// finish_scalar.hpp (and so the portable steps) bit for bit: the same products added in the
// same order (even and odd motors in two partial sums, joined at the end), the same float
// compares for the codes (upper first, so upper wins) and for the saturation signs. Its gains
// are what GCC does not emit from C++: rows loaded by one vldm, the outputs and thrust stored
// by vstm, each compare a vcmpe, a vmrs and a branch not taken for a motor between its limits
// (the code set out of line), the codes one word per four motors with the stopped ones (code
// 2) merged in by three integer instructions (instead of a byte loop after the pass).
// Products by vmul then vadd, not vmla: vmla takes 3 cycles on the Cortex-M4 against 1 + 1
// (clip_cycle_m4_asm.hpp says the same). The limits may have any sign here (float compares),
// unlike the clip cycle's integer ones. Sections 2 and 4.4 of that cycle: cycle_m4.hpp.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mixer/feedback.hpp"
#include "mixer/finish_scalar.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/result.hpp"
#include "mixer/state.hpp"
#include "mixer/types.hpp"

#if defined(__GNUC__) && defined(__thumb2__) && defined(__ARM_FP) && (__ARM_FP & 4) && \
    !defined(MIXER_PORTABLE_ONLY)
#define MIXER_FINISH_M4 1
#endif

MIXER_FP_STRICT_BEGIN
namespace mixer {

template <int N, int M>
inline constexpr bool kFinishM4 = M == 4 && (N == 4 || N == 8);

// The general cycle of a Mixer linking L (linked.hpp) runs finish_m4 (it is the common one:
// not a clip-only Mixer's, cycle.hpp), which writes state.previous too: y, loaded for the
// outputs by one vldm, goes there by one more vstm (a copy loop: 16 instructions).
template <typename L, int N, int M>
inline constexpr bool kFinishM4Previous =
#if defined(MIXER_FINISH_M4)
    !L::only(Algorithm::Clip) && kFinishM4<N, M>;
#else
    false;
#endif

#if defined(MIXER_FINISH_M4)
// Registers: s0-s3 / s4-s7 the partial sums of the even / odd motors, s10, s11 a motor's
// at_lo, at_hi, then s8-s11 its effectiveness row, s12-s19 the thrust of up to eight motors
// (s16-s31 are callee-saved: 4 rotors take none of them, 8 rotors four, which the caller's
// frame saves already);
// r4 the stopped flags of four motors (bytes 0 or 1), r5 their codes (one byte each); the
// pointer operands past their last use are scratch (fewer registers for the caller). Motor I
// (K = I mod 4, its thrust in sT): the code, out of line unless strictly between at_lo and
// at_hi, then its products (FB: MIXER_F4_FIRST for motors 0 and 1, else MIXER_F4_ADD).
#define MIXER_F4_MOTOR(T, I, K, FB, P0, P1, P2, P3)                                       \
  "vldr s10, [%[bnd], #(16 * " #I " + 8)]\n\tvldr s11, [%[bnd], #(16 * " #I " + 12)]\n\t"  \
  "vcmpe.f32 s" #T ", s11\n\tvmrs APSR_nzcv, fpscr\n\tbge .Lf4hi" #T "_%=\n\t"            \
  "vcmpe.f32 s" #T ", s10\n\tvmrs APSR_nzcv, fpscr\n\tbls .Lf4lo" #T "_%=\n"              \
  ".Lf4c" #T "_%=:\n\tvldmia %[eff]!, {s8-s11}\n\t" FB(P0, 8, T) FB(P1, 9, T)              \
  FB(P2, 10, T) FB(P3, 11, T)
#define MIXER_F4_FIRST(P, E, T) "vmul.f32 s" #P ", s" #E ", s" #T "\n\t"
#define MIXER_F4_ADD(P, E, T) \
  "vmul.f32 s" #E ", s" #E ", s" #T "\n\tvadd.f32 s" #P ", s" #P ", s" #E "\n\t"
// Codes +1 (t >= at_hi) and -1 (t <= at_lo, not at_hi) of the motor in sT, byte K of r5.
#define MIXER_F4_MOTOR_LIMIT(T, K)                                                        \
  ".Lf4hi" #T "_%=:\n\torr r5, r5, #(1 << (8 * " #K "))\n\tb .Lf4c" #T "_%=\n\t"          \
  ".Lf4lo" #T "_%=:\n\torr r5, r5, #(0xff << (8 * " #K "))\n\tb .Lf4c" #T "_%=\n\t"
// Motors B..B+3 (thrust in sT0..sT0+3; F0, F1: the product macros of the first two): their
// codes, a stopped motor's byte replaced by 2 (flags from [st, #SO]), stored to [res, #CO].
#define MIXER_F4_GROUP(T0, T1, T2, T3, B0, B1, B2, B3, F0, SO, CO)                        \
  "ldr r4, [%[st], #%c[" SO "]]\n\tmovs r5, #0\n\t"                                       \
  MIXER_F4_MOTOR(T0, B0, 0, F0, 0, 1, 2, 3) MIXER_F4_MOTOR(T1, B1, 1, F0, 4, 5, 6, 7)     \
  MIXER_F4_MOTOR(T2, B2, 2, MIXER_F4_ADD, 0, 1, 2, 3)                                     \
  MIXER_F4_MOTOR(T3, B3, 3, MIXER_F4_ADD, 4, 5, 6, 7)                                     \
  "rsb %[t], r4, r4, lsl #8\n\tbic r5, r5, %[t]\n\torr r5, r5, r4, lsl #1\n\t"          \
  "str r5, [%[res], #%c[" CO "]]\n\t"
#define MIXER_F4_GROUP_LIMITS(T0, T1, T2, T3)                                             \
  MIXER_F4_MOTOR_LIMIT(T0, 0) MIXER_F4_MOTOR_LIMIT(T1, 1) MIXER_F4_MOTOR_LIMIT(T2, 2)     \
  MIXER_F4_MOTOR_LIMIT(T3, 3)
// Saturation sign of axis J (achieved in sJ, sanitized command in sS, tol in s12): +1 if
// s > sum + tol, else -1 if s < sum - tol (bmi: false when unordered, as the C++ compare).
#define MIXER_F4_SATURATION(J, S)                                                         \
  "vadd.f32 s13, s" #J ", s12\n\tvsub.f32 s14, s" #J ", s12\n\t"                           \
  "vcmpe.f32 s" #S ", s13\n\tvmrs APSR_nzcv, fpscr\n\tbgt .Lf4sh" #J "_%=\n\t"            \
  "vcmpe.f32 s" #S ", s14\n\tvmrs APSR_nzcv, fpscr\n\tbmi .Lf4sl" #J "_%=\n"              \
  ".Lf4sc" #J "_%=:\n\t"
#define MIXER_F4_SATURATION_SET(J)                                                        \
  ".Lf4sh" #J "_%=:\n\torr r5, r5, #(1 << (8 * " #J "))\n\tb .Lf4sc" #J "_%=\n\t"         \
  ".Lf4sl" #J "_%=:\n\torr r5, r5, #(0xff << (8 * " #J "))\n\tb .Lf4sc" #J "_%=\n\t"
// After the motors (t: MixResult::achieved; the tolerance built in bnd): achieved = even +
// odd and unallocated = demand - achieved (adjacent arrays: one vstm), the saturation signs.
// demand and sanitized are loaded before that store: they may be those arrays (CycleArray, result.hpp).
#define MIXER_F4_TAIL                                                                     \
  "vadd.f32 s0, s0, s4\n\tvadd.f32 s1, s1, s5\n\tvadd.f32 s2, s2, s6\n\t"                 \
  "vadd.f32 s3, s3, s7\n\tvldmia %[dem], {s8-s11}\n\tvsub.f32 s4, s8, s0\n\t"             \
  "vsub.f32 s5, s9, s1\n\tvsub.f32 s6, s10, s2\n\tvsub.f32 s7, s11, s3\n\t"               \
  "vldmia %[san], {s8-s11}\n\tvstmia %[t], {s0-s7}\n\tmovw %[bnd], #%c[tlo]\n\t"        \
  "movt %[bnd], #%c[thi]\n\tvmov s12, %[bnd]\n\tmovs r5, #0\n\t"                      \
  MIXER_F4_SATURATION(0, 8) MIXER_F4_SATURATION(1, 9) MIXER_F4_SATURATION(2, 10)          \
  MIXER_F4_SATURATION(3, 11) "str r5, [%[t], #32]\n\tb .Lf4end_%=\n\t"                      \
  MIXER_F4_SATURATION_SET(0) MIXER_F4_SATURATION_SET(1) MIXER_F4_SATURATION_SET(2)        \
  MIXER_F4_SATURATION_SET(3)

// finish_scalar plus the stopped motors' codes (cycle.hpp's finish_cycle): bounds:
// PreparedTables::clip_bounds; y, thrust: dim N (the same array when f = 0); previous: the
// state's, set to y; stopped: the state's flags; sanitized, demand: dim 4. Writes every
// field of result but flags.
template <int N>
MIXER_INLINE void finish_m4(const float (&effectiveness_columns)[N][4],
                            const float (&bounds)[N][kClipBounds], const float (&y)[N],
                            float (&previous)[N], const float (&thrust)[N],
                            const bool (&stopped)[N],
                            const float (&sanitized)[4], const float (&demand)[4],
                            MixResult<N, 4>& result) {
  using R = MixResult<N, 4>;
  static_assert(offsetof(R, outputs) == 0 && offsetof(R, achieved) == offsetof(R, thrust) + 4 * N);
  static_assert(offsetof(R, unallocated) == offsetof(R, achieved) + 16);
  static_assert(offsetof(R, saturation) == offsetof(R, achieved) + 32);
  const float* eff = effectiveness_columns[0];
  const float* bnd = bounds[0];
  const float* t = thrust;  // may be y's address: its own operand (a register of its own)
  const float* yp = y;
  const bool* st = stopped;
  constexpr std::uint32_t kTol = __builtin_bit_cast(std::uint32_t, kSaturationTolerance);
#define MIXER_F4_OPERANDS                                                                 \
  : [eff] "+r"(eff), [bnd] "+r"(bnd), [t] "+r"(t), [y] "+r"(yp), [st] "+r"(st)           \
  : [res] "r"(&result), [san] "r"(sanitized), [dem] "r"(demand), [prev] "r"(previous), \
    [tlo] "i"(kTol & 0xffffu), [thi] "i"(kTol >> 16), [so0] "i"(0), [so1] "i"(4),         \
    [co0] "i"(offsetof(R, motor_limit)), [co1] "i"(offsetof(R, motor_limit) + 4),         \
    [to] "i"(offsetof(R, thrust)), [ao] "i"(offsetof(R, achieved))                         \
  : "r4", "r5", "cc", "memory", "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8",     \
    "s9", "s10", "s11", "s12", "s13", "s14", "s15"
  if constexpr (N == 4) {
    __asm volatile("vldmia %[y], {s8-s11}\n\tvstmia %[res], {s8-s11}\n\t"
                   "vstmia %[prev], {s8-s11}\n\t"
                   "vldmia %[t], {s12-s15}\n\tadd %[t], %[res], #%c[to]\n\t"
                   "vstmia %[t], {s12-s15}\n\t"
                   MIXER_F4_GROUP(12, 13, 14, 15, 0, 1, 2, 3, MIXER_F4_FIRST, "so0", "co0")
                   "add %[t], %[res], #%c[ao]\n\t" MIXER_F4_TAIL
                   MIXER_F4_GROUP_LIMITS(12, 13, 14, 15) ".Lf4end_%=:\n\t"
                   MIXER_F4_OPERANDS);
  } else {
    __asm volatile("vldmia %[y], {s8-s15}\n\tvstmia %[res], {s8-s15}\n\t"
                   "vstmia %[prev], {s8-s15}\n\t"
                   "vldmia %[t], {s12-s19}\n\tadd %[t], %[res], #%c[to]\n\t"
                   "vstmia %[t], {s12-s19}\n\t"
                   MIXER_F4_GROUP(12, 13, 14, 15, 0, 1, 2, 3, MIXER_F4_FIRST, "so0", "co0")
                   MIXER_F4_GROUP(16, 17, 18, 19, 4, 5, 6, 7, MIXER_F4_ADD, "so1", "co1")
                   "add %[t], %[res], #%c[ao]\n\t" MIXER_F4_TAIL
                   MIXER_F4_GROUP_LIMITS(12, 13, 14, 15) MIXER_F4_GROUP_LIMITS(16, 17, 18, 19)
                   ".Lf4end_%=:\n\t"
                   MIXER_F4_OPERANDS, "s16", "s17", "s18", "s19");
  }
#undef MIXER_F4_OPERANDS
}
#endif

MIXER_FP_STRICT_END
}  // namespace mixer
