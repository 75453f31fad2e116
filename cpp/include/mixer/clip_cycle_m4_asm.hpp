// The instructions of the Cortex-M4F clip cycle (clip_cycle_m4.hpp, which explains the
// method), as string pieces of its one asm statement. Registers: s0-s3 demand, s4-s7 the
// sanitized command, s8-s15 a motor's mix and effectiveness rows, s16-s19 / s20-s23 the
// partial sums of the even / odd motors, s24-s31 the outputs y of up to eight motors; r4 the
// stopped flags of four motors (bytes 0 or 1), r5 / r6 the codes of motors 0-3 / 4-7 (one
// byte each), r4 then the saturation codes, lr the result's flags (one stm stores the four:
// the fields are adjacent), r8-r11 a motor's lo, hi, at_lo, at_hi, r12 its sum. Labels
// carry %= (unique per asm).
#pragma once

// Motor K (0..3) of a group: the sum into sY (table order), then its code in rC's byte K and
// y in sY, out of line unless neither stopped nor at a limit (then y = sum, code 0): stopped,
// code 2 and y = +0; else sum <= at_lo, code -1 and y = max(sum, lo); else sum >= at_hi,
// code +1 and y = min(sum, hi) (each leaves the other limit alone: at_lo < at_hi). Then y's
// products into the partial sums sP0..sP3 (FB: MIXER_M4_FIRST for the first two motors, whose
// sums start there, else vmul into the row's register and vadd). vmla, FPv4's unfused
// multiply-add, would give the same floats in fewer instructions, but takes 3 cycles on the
// Cortex-M4 (its TRM) against 1 + 1 for vmul and vadd: fewer instructions, a slower cycle.
// The stopped test first (r4 shifted by SH: the flag into C; lsrs and bcs, 2 cycles as the
// sbfx and bic it replaces), so no limit path need look at it; y goes back to sY only where
// it changes (a conditional vmov out of line), the code 2 is rC's start (MIXER_M4_GROUP).
#define MIXER_M4_MOTOR(Y, SH, FB, P0, P1, P2, P3)                                          \
  "vldmia %[rec]!, {s8-s15}\n\tldmia %[rec]!, {r8-r11}\n\t"                               \
  "vmul.f32 s" #Y ", s8, s0\n\tvmul.f32 s9, s9, s1\n\tvadd.f32 s" #Y ", s" #Y ", s9\n\t"  \
  "vmul.f32 s10, s10, s2\n\tvadd.f32 s" #Y ", s" #Y ", s10\n\tvmul.f32 s11, s11, s3\n\t"    \
  "vadd.f32 s" #Y ", s" #Y ", s11\n\tvmov r12, s" #Y "\n\t"                                  \
  "lsrs r4, r4, #" #SH "\n\tbcs .Lm4z" #Y "_%=\n\t"                                         \
  "cmp r12, r10\n\tble .Lm4lo" #Y "_%=\n\tcmp r12, r11\n\tbge .Lm4hi" #Y "_%=\n"         \
  ".Lm4y" #Y "_%=:\n\t" FB(P0, 12, Y) FB(P1, 13, Y) FB(P2, 14, Y) FB(P3, 15, Y)
// A product into a partial sum: the first (sP = sE * sY) and the others (sP += sE * sY).
#define MIXER_M4_FIRST(P, E, Y) "vmul.f32 s" #P ", s" #E ", s" #Y "\n\t"
#define MIXER_M4_ADD(P, E, Y) \
  "vmul.f32 s" #E ", s" #E ", s" #Y "\n\tvadd.f32 s" #P ", s" #P ", s" #E "\n\t"
// Out of line: stopped (y = +0: the sum is finite, prepare_clip_words' bound), then the
// limits, codes set by LO / HI (the byte is 0 before: adds where the immediate fits 16 bits).
#define MIXER_M4_MOTOR_LIMIT(Y, LO, HI)                                                   \
  ".Lm4z" #Y "_%=:\n\tvsub.f32 s" #Y ", s" #Y ", s" #Y "\n\tb .Lm4y" #Y "_%=\n\t"          \
  ".Lm4lo" #Y "_%=:\n\t" LO "\n\tcmp r12, r8\n\tit le\n\tvmovle s" #Y ", r8\n\t"          \
  "b .Lm4y" #Y "_%=\n\t.Lm4hi" #Y "_%=:\n\t" HI "\n\tcmp r12, r9\n\tit ge\n\t"            \
  "vmovge s" #Y ", r9\n\tb .Lm4y" #Y "_%=\n\t"
#define MIXER_M4_GROUP_LIMITS(C, Y0, Y1, Y2, Y3)                                          \
  MIXER_M4_MOTOR_LIMIT(Y0, "adds " C ", #0xff", "adds " C ", #1")                         \
  MIXER_M4_MOTOR_LIMIT(Y1, "orr " C ", " C ", #0xff00", "orr " C ", " C ", #0x100")       \
  MIXER_M4_MOTOR_LIMIT(Y2, "orr " C ", " C ", #0xff0000", "orr " C ", " C ", #0x10000")   \
  MIXER_M4_MOTOR_LIMIT(Y3, "orr " C ", " C ", #0xff000000", "orr " C ", " C ", #0x1000000")
// Four motors (FB: MIXER_M4_FIRST for the first group, else MIXER_M4_ADD): stopped flags
// from [st, #SO] (bytes 0 or 1: shifted left by one, the codes' start, 2 where stopped),
// codes into C (stored with the saturation codes, one stm).
#define MIXER_M4_GROUP(C, Y0, Y1, Y2, Y3, FB, SO)                                         \
  "ldr r4, [%[st], #%c[" SO "]]\n\tlsls " C ", r4, #1\n\t"                                 \
  MIXER_M4_MOTOR(Y0, 1, FB, 16, 17, 18, 19) MIXER_M4_MOTOR(Y1, 8, FB, 20, 21, 22, 23)     \
  MIXER_M4_MOTOR(Y2, 8, MIXER_M4_ADD, 16, 17, 18, 19)                                     \
  MIXER_M4_MOTOR(Y3, 8, MIXER_M4_ADD, 20, 21, 22, 23)

// sanitize_command on command entry X (axis J, its mask T: all ones for a range that starts
// at 0, else 0x7fffffff). In range (X & T <= bits(1.0f): finite, and >= 0 if from 0) X is
// its own sanitized value and demand (the head moves all four, two a vmov, before the tests
// and after them); else MIXER_M4_AXIS_SLOW, out of line.
#define MIXER_M4_AXIS_IN(J, X, T)                                                         \
  "and " #T ", " #T ", " #X "\n\tcmp " #T ", #0x3f800000\n\tbhi .Lm4s" #J "_%=\n"         \
  ".Lm4b" #J "_%=:\n\t"
// Non-finite -> +0 (kFlagInputInvalid), the sanitized value to sS, then |X| > 1 -> sign |
// 1.0f, then < 0 -> +0 if T's sign (X < 0 in a range from 0): exactly sanitize_command.
#define MIXER_M4_AXIS_SLOW(J, X, T, S)                                                    \
  ".Lm4s" #J "_%=:\n\tbic %[cmd], " #X ", #0x80000000\n\tcmp %[cmd], #0x7f800000\n\t"     \
  "ittt hs\n\tmovhs " #X ", #0\n\torrhs %[flg], %[flg], #1\n\tmovhs %[cmd], #0\n\t"       \
  "vmov s" #S ", " #X "\n\tcmp %[cmd], #0x3f800000\n\titt hi\n\t"                          \
  "andhi " #X ", " #X ", #0x80000000\n\torrhi " #X ", " #X ", #0x3f800000\n\t"            \
  "bic " #X ", " #X ", " #T ", asr #31\n\tb .Lm4b" #J "_%=\n\t"
#define MIXER_M4_HEAD                                                                     \
  "ldmia %[cmd], {r8-r11}\n\tvmov s4, s5, r8, r9\n\tvmov s6, s7, r10, r11\n\t"          \
  "ldmia %[rec]!, {r4, r5, r6, r12, lr}\n\t"                                             \
  MIXER_M4_AXIS_IN(0, r8, r4) MIXER_M4_AXIS_IN(1, r9, r5)                                 \
  MIXER_M4_AXIS_IN(2, r10, r6) MIXER_M4_AXIS_IN(3, r11, r12)                              \
  "vmov s0, s1, r8, r9\n\tvmov s2, s3, r10, r11\n\t"

// Saturation code of axis J (achieved in sA, sanitized command in sS, tol in s8): -1 if
// sum - tol > s, else +1 if s > sum + tol (the two exclude each other), set out of line.
#define MIXER_M4_SATURATION_TESTS(J, A, S)                                                \
  "vadd.f32 s9, s" #A ", s8\n\tvsub.f32 s10, s" #A ", s8\n\t"                              \
  "vcmp.f32 s10, s" #S "\n\tvmrs APSR_nzcv, fpscr\n\tbgt .Lm4lo" #J "_%=\n\t"             \
  "vcmp.f32 s" #S ", s9\n\tvmrs APSR_nzcv, fpscr\n\t"
#define MIXER_M4_SATURATION(J, A, S) \
  MIXER_M4_SATURATION_TESTS(J, A, S) "bgt .Lm4hi" #J "_%=\n.Lm4c" #J "_%=:\n\t"
#define MIXER_M4_SATURATION_LO(J) \
  ".Lm4lo" #J "_%=:\n\torr r4, r4, #(0xff << (8 * " #J "))\n\tb .Lm4c" #J "_%=\n\t"
#define MIXER_M4_SATURATION_SET(J)                                                        \
  MIXER_M4_SATURATION_LO(J) ".Lm4hi" #J "_%=:\n\torr r4, r4, #(1 << (8 * " #J "))\n\t"     \
  "b .Lm4c" #J "_%=\n\t"
// After the stores (res: MixResult::achieved; rec: the tolerance word): achieved = even +
// odd and unallocated = demand - achieved (s16-s23: the two arrays are adjacent, one vstm),
// then the saturation codes into r4 (0 already: the last group's shifts moved out its
// flags, bools 0 or 1). The last test branches (taken) over its own +1 and the cold pieces
// (MIXER_M4_COLD, the motors' MIXER_M4_GROUP_LIMITS) to MIXER_M4_END, which stores the
// codes: one taken branch instead of a test not taken (1 cycle) and a branch over them.
#define MIXER_M4_TAIL                                                                     \
  "vadd.f32 s16, s16, s20\n\tvadd.f32 s17, s17, s21\n\t"                                  \
  "vadd.f32 s18, s18, s22\n\tvadd.f32 s19, s19, s23\n\t"                                  \
  "vsub.f32 s20, s0, s16\n\tvsub.f32 s21, s1, s17\n\t"                                    \
  "vsub.f32 s22, s2, s18\n\tvsub.f32 s23, s3, s19\n\tvstmia %[res]!, {s16-s23}\n\t"       \
  "vldr s8, [%[rec]]\n\t"                                                                 \
  MIXER_M4_SATURATION(0, 16, 4) MIXER_M4_SATURATION(1, 17, 5)                             \
  MIXER_M4_SATURATION(2, 18, 6) MIXER_M4_SATURATION_TESTS(3, 19, 7) "ble .Lm4c3_%=\n\t"   \
  "orr r4, r4, #0x1000000\n\tb .Lm4c3_%=\n\t"
#define MIXER_M4_COLD                                                                     \
  MIXER_M4_AXIS_SLOW(0, r8, r4, 4) MIXER_M4_AXIS_SLOW(1, r9, r5, 5)                       \
  MIXER_M4_AXIS_SLOW(2, r10, r6, 6) MIXER_M4_AXIS_SLOW(3, r11, r12, 7)                    \
  MIXER_M4_SATURATION_SET(0) MIXER_M4_SATURATION_SET(1) MIXER_M4_SATURATION_SET(2)        \
  MIXER_M4_SATURATION_LO(3)
// LIST: the code registers (saturation, then motors 0-3, 4-7), one stm to adjacent fields.
#define MIXER_M4_END(LIST) ".Lm4c3_%=:\n\tstmia %[res], {" LIST "}\n\t"
