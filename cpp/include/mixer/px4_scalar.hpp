// PX4's sequential desaturation (px4_desaturate.hpp) for a target without SIMD (a Cortex-M):
// the same floats, with less work and little code. The steps run as a plan worked out once
// per (tables, config) (Px4Plan, px4_column.hpp): one loop over it and one copy of each loop
// over the motors (out of line), instead of the airmode's steps inlined one by one. A motor
// whose x lies inside its limits (Px4Window: one integer compare on the bits of x) adds no
// term to compute_desaturation_gain, so its divisions and selects are skipped (they would
// give terms of the signs that min(0, ...) and max(0, ...) ignore), and the final clip
// leaves it as it is.
#pragma once

#include <cstdint>
#include <cstring>

#include "mixer/clip.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/px4_column.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// Bit i set: motor i outside `window`, dim N (unrolled, branch-free).
template <int N>
MIXER_NOINLINE std::uint32_t outside_mask(const float (&x)[N], std::uint32_t base,
                                          std::uint32_t span) {
  std::uint32_t outside = 0u;
  MIXER_UNROLL
  for (int i = 0; i < N; ++i) {
    std::uint32_t bits = 0u;
    std::memcpy(&bits, &x[i], sizeof bits);
    if (bits - base > span) outside |= 1u << i;
  }
  return outside;
}

// compute_desaturation_gain (px4_desaturate.hpp) over the motors of `outside` (those outside
// the column's window, in motor order: min and max are exact, any order gives the same
// floats); yaw: with mix_yaw's bounds. Past its own limits a motor has both terms positive
// (x past the bound that raises the gain: only `raise` counts) or both negative (only
// `lower` counts), so one division is enough; any other motor has raise <= 0 <= lower,
// ignored either way.
template <int N>
MIXER_NOINLINE float scalar_gain(const Px4Column<N>& column, bool yaw, std::uint32_t outside,
                                 const float (&x)[N]) {
  const float* const up = yaw ? column.up_yaw : column.up;
  const float* const down = yaw ? column.down_yaw : column.down;
  float lowest = 0.0f;
  float highest = 0.0f;
  while (outside != 0u) {
    const int i = __builtin_ctz(outside);
    outside &= outside - 1u;
    const float raise = (up[i] - x[i]) / column.safe[i];
    if (raise > 0.0f) {
      highest = raise > highest ? raise : highest;
    } else {
      const float lower = (down[i] - x[i]) / column.safe[i];
      lowest = lower < lowest ? lower : lowest;
    }
  }
  return lowest + highest;
}

// x += k v, dim N (unrolled).
template <int N>
MIXER_NOINLINE void scalar_add(float (&x)[N], const float (&v)[N], float k) {
  MIXER_UNROLL
  for (int i = 0; i < N; ++i) {
    x[i] += k * v[i];
  }
}

// px4_mix (px4_desaturate.hpp) by its plan, then the final clip to [lo, hi] (limits: that
// window): columns, demand: table order (dim M); x: dim N.
template <int N, int M>
MIXER_INLINE void px4_mix_scalar(const Px4Column<N> (&columns)[M], const Px4Plan& plan,
                                 const float (&demand)[M], Px4Window limits,
                                 const float (&lo)[N], const float (&hi)[N], float (&x)[N]) {
  MIXER_UNROLL
  for (int i = 0; i < N; ++i) {
    x[i] = 0.0f;
  }
  // The motors outside `window` while x is unchanged: a step that changes nothing leaves
  // them for the next one (with no motor outside, every gain is 0 until x changes).
  std::uint32_t outside = 0u;
  Px4Window window{0xffffffffu, 0u};
  bool known = false;
  for (int s = 0; s < plan.count; ++s) {
    const Px4Step step = plan.step[s];
    const Px4Column<N>& column = columns[step.column];
    if (step.kind == Px4StepKind::Add) {
      scalar_add(x, column.v, demand[step.column]);
      known = false;
      continue;
    }
    // minimize_saturation: x += k1 v, then x += (k2 = half the remaining gain) v.
    const bool yaw = step.kind == Px4StepKind::DesaturateYaw;
    const Px4Window& own = yaw ? column.window_yaw : column.window;
    if (!known || own.base != window.base || own.span != window.span) {
      window = own;
      outside = outside_mask(x, window.base, window.span);
      known = true;
    }
    if (outside == 0u) {
      continue;  // k1 = 0
    }
    const float k1 = scalar_gain(column, yaw, outside, x);
    if (k1 == 0.0f || (step.kind == Px4StepKind::Reduce && k1 > 0.0f)) {
      continue;
    }
    scalar_add(x, column.v, k1);
    const float k2 = 0.5f * scalar_gain(column, yaw, outside_mask(x, window.base, window.span), x);
    scalar_add(x, column.v, k2);
    known = false;
  }
  outside = outside_mask(x, limits.base, limits.span);
  while (outside != 0u) {
    const int i = __builtin_ctz(outside);
    outside &= outside - 1u;
    x[i] = clamp_value(x[i], lo[i], hi[i]);
  }
}

MIXER_FP_STRICT_END
}  // namespace mixer
