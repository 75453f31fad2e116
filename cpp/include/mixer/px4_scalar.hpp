// PX4's sequential desaturation (px4_desaturate.hpp) for a target without SIMD (a Cortex-M):
// the same floats, with less work and little code. The steps run as a plan worked out once
// per (tables, config) (Px4Plan, px4_column.hpp): one loop over it, with x in registers (8
// motors on a Cortex-M4F: in memory, for cycle_m4.hpp's vldm / vstm adds) and one copy of
// each loop over the motors (unrolled), instead of the airmode's steps inlined one by one.
// A motor whose x lies inside its limits (Px4Window: one integer compare on the bits of x)
// adds no term to compute_desaturation_gain, so its divisions and selects are skipped (they
// would give terms of the signs that min(0, ...) and max(0, ...) ignore), and the final clip
// leaves it as it is.
#pragma once

#include <cstdint>

#include "mixer/clip.hpp"
#include "mixer/cycle_m4.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/px4_column.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// x outside `window` (Px4Window, one integer compare on its bits).
MIXER_INLINE bool outside_window(float x, const Px4Window& window) {
  return __builtin_bit_cast(std::uint32_t, x) - window.base > window.span;
}

// Hides i's value from the optimizer, so that the code after it stays one copy (GCC would
// otherwise copy it once per value i can have, which costs flash for no fewer instructions).
MIXER_INLINE void hide_value(int& i) {
#if defined(__GNUC__)
  __asm__("" : "+r"(i));
#endif
}

// A switch value that cannot occur: no range check before the jump table.
MIXER_INLINE void assume_unreachable() {
#if defined(__GNUC__)
  __builtin_unreachable();
#endif
}

// compute_desaturation_gain (px4_desaturate.hpp) over the motors outside `window` (min and
// max are exact: any order gives the same floats); up, down: the column's bounds, or mix_yaw's.
// Past its own limits a motor has both terms positive (x past the bound that raises the gain:
// only `raise` counts) or both negative (only `lower` counts), so one division is enough; any
// other motor has raise <= 0 <= lower, ignored either way. x stays in registers: the motors
// are tested in line, one after the other, by a switch that resumes after the last motor
// found, so that one copy of the term serves every motor (a copy per motor: 0.4 KB more).
#define MIXER_PX4_TEST(k)                                    \
  case k:                                                    \
    if (k < N && outside_window(x[k < N ? k : 0], window)) { \
      hit = k;                                               \
      xi = x[k < N ? k : 0];                                 \
      break;                                                 \
    }                                                        \
    [[fallthrough]];
#define MIXER_PX4_SCAN                                                         \
  switch (next) {                                                              \
    MIXER_PX4_TEST(0) MIXER_PX4_TEST(1) MIXER_PX4_TEST(2) MIXER_PX4_TEST(3)     \
    MIXER_PX4_TEST(4) MIXER_PX4_TEST(5) MIXER_PX4_TEST(6) MIXER_PX4_TEST(7)     \
    MIXER_PX4_TEST(8) MIXER_PX4_TEST(9) MIXER_PX4_TEST(10) MIXER_PX4_TEST(11)   \
    MIXER_PX4_TEST(12) MIXER_PX4_TEST(13) MIXER_PX4_TEST(14) MIXER_PX4_TEST(15) \
    case 16:                                                                   \
      break;                                                                   \
    default:                                                                   \
      assume_unreachable(); /* next <= N <= 16 */                              \
  }
template <int N>
MIXER_INLINE float scalar_gain(const float* safe, const float* up, const float* down,
                               const Px4Window& window, const float (&x)[N]) {
  static_assert(N >= 1 && N <= 16, "the switch below tests up to 16 motors");
  float lowest = 0.0f;
  float highest = 0.0f;
  int next = 0;  // the first motor not yet tested
  // x in memory (kPx4XInMemory): the first scan is a copy of its own, from motor 0 without the
  // switch, after which GCC keeps the window in registers (else an ldrd a motor tested).
  for (bool first = kPx4XInMemory<N>;; first = false) {
    int hit = N;
    float xi = 0.0f;
    if (first) {
      MIXER_PX4_SCAN
    } else {
      MIXER_PX4_SCAN
    }
    if (hit == N) break;
    hide_value(hit);
    next = hit + 1;
    const float raise = (up[hit] - xi) / safe[hit];
    if (raise > 0.0f) {
      highest = raise > highest ? raise : highest;
    } else {
      const float lower = (down[hit] - xi) / safe[hit];
      lowest = lower < lowest ? lower : lowest;
    }
  }
  return lowest + highest;
}

// px4_mix (px4_desaturate.hpp) by its plan, then the final clip to [lo, hi] (limits: that
// window): columns, demand: table order (dim M); out: dim N. x in registers, or in out
// (kPx4XInMemory); every loop over the motors unrolled, each in one copy: the adds and gains
// of all steps run through them.
// Out of line: the registers are its own (and px4's code has one name in the image).
template <int N, int M>
MIXER_NOINLINE void px4_mix_scalar(const Px4Column<N> (&columns)[M], const Px4Plan& plan,
                                   const float (&demand)[M], Px4Window limits,
                                   const float (&lo)[N], const float (&hi)[N],
                                   float (&out)[N]) {
  float local[N];
  float(&x)[N] = kPx4XInMemory<N> ? out : local;
  zero_x(x);
  for (int s = 0; s < plan.count; ++s) {
    const Px4Step step = plan.step[s];
    const Px4Column<N>& column = columns[step.column];
    const bool yaw = step.kind == Px4StepKind::DesaturateYaw;
    const Px4Window& window = yaw ? column.window_yaw : column.window;
    const float* const up = yaw ? column.up_yaw : column.up;
    const float* const down = yaw ? column.down_yaw : column.down;
    // pass 0: x += d v (an Add step); 1, 2: minimize_saturation's x += k1 v, then k2 v.
    int pass = step.kind == Px4StepKind::Add ? 0 : 1;
    for (;;) {
      float k = demand[step.column];
      if (pass != 0) {
        k = scalar_gain(column.safe, up, down, window, x);
        if (pass == 2) {
          k = 0.5f * k;
        } else if (k == 0.0f || (step.kind == Px4StepKind::Reduce && k > 0.0f)) {
          break;
        }
      }
      add_column(x, column.v, k);
      if (pass != 1) break;
      pass = 2;
    }
  }
  if constexpr (!kPx4XInMemory<N>) {
    MIXER_UNROLL
    for (int i = 0; i < N; ++i) {
      out[i] = x[i];
    }
    for (int i = 0; i < N; ++i) {
      if (outside_window(out[i], limits)) out[i] = clamp_value(out[i], lo[i], hi[i]);
    }
    return;
  }
  // x in out: the motors tested in line as in scalar_gain (4 instructions a motor inside its
  // limits; a loop: 8), one copy of the clamp for those outside.
  const Px4Window& window = limits;
  for (int next = 0;;) {
    int hit = N;
    float xi = 0.0f;
    MIXER_PX4_SCAN
    if (hit == N) break;
    hide_value(hit);
    next = hit + 1;
    out[hit] = clamp_value(xi, lo[hit], hi[hit]);
  }
}
#undef MIXER_PX4_SCAN
#undef MIXER_PX4_TEST

MIXER_FP_STRICT_END
}  // namespace mixer
