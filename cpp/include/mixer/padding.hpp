// Inert padding motors for SSE2 (docs/mixer.md, no change to any output): a rotor count
// that is not a multiple of 4 gets P - N more motors inside the prepared data, so that the
// 4-wide code runs for every count (the register-only clip cycle, clip_cycle_sse2.hpp, and
// px4's desaturation loops, which GCC vectorizes only for a multiple of 4) and a hexarotor
// costs per rotor what an octorotor does. A padding motor changes nothing, float for float:
// - clip: mix 0 and limits lo = hi = 0, so its y is +0; effectiveness -0, so its products
//   are -0, and x + -0 is x for every x, -0 included (motor 1 of N = 1 gets +0: the odd
//   partial sum of effectiveness_times starts at +0 there);
// - px4: v = 0 (x stays +-0), divisor 1 and bounds -FLT_MAX, FLT_MAX, so its gain terms
//   have the signs that desaturation_gain ignores (a skipped motor, px4_column.hpp).
// Only the first N outputs are ever stored.
#pragma once

#include <cfloat>

#include "mixer/fp_strict.hpp"
#include "mixer/output_stage.hpp"
#include "mixer/px4_column.hpp"
#include "mixer/tables.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

#if defined(__SSE2__)
template <int N>
inline constexpr bool kPadding = N % 4 != 0;
#else
template <int N>
inline constexpr bool kPadding = false;  // no SIMD: the loops run over the N motors only
#endif

template <int N, int M>
struct Padding {
  static constexpr int P = (N + 3) / 4 * 4;
  alignas(16) float mix_columns[M][P] = {};
  alignas(16) float effectiveness_columns[P][M] = {};
  MotorLimits<P> limits{};
  Px4Column<P> px4_columns[M] = {};
};
struct NoPadding {};

// The prepared data (dim N, prepared_tables.hpp) with the padding motors after motor N - 1.
template <int N, int M>
constexpr void fill_padding(const float (&mix_columns)[M][N],
                            const float (&effectiveness_columns)[N][M],
                            const MotorLimits<N>& limits, const Px4Column<N> (&px4)[M],
                            Padding<N, M>& padded) {
  for (int i = 0; i < padded.P; ++i) {
    const bool real = i < N;
    const int k = real ? i : 0;
    const float zero = N == 1 && i == 1 ? 0.0f : -0.0f;
    for (int j = 0; j < M; ++j) {
      padded.mix_columns[j][i] = real ? mix_columns[j][k] : 0.0f;
      padded.effectiveness_columns[i][j] = real ? effectiveness_columns[k][j] : zero;
      Px4Column<Padding<N, M>::P>& c = padded.px4_columns[j];
      c.v[i] = real ? px4[j].v[k] : 0.0f;
      c.safe[i] = real ? px4[j].safe[k] : 1.0f;
      c.up[i] = real ? px4[j].up[k] : -FLT_MAX;
      c.down[i] = real ? px4[j].down[k] : FLT_MAX;
      c.up_yaw[i] = real ? px4[j].up_yaw[k] : -FLT_MAX;
      c.down_yaw[i] = real ? px4[j].down_yaw[k] : FLT_MAX;
    }
    padded.limits.lo[i] = real ? limits.lo[k] : 0.0f;
    padded.limits.hi[i] = real ? limits.hi[k] : 0.0f;
    padded.limits.y_lo[i] = real ? limits.y_lo[k] : 0.0f;
    padded.limits.y_hi[i] = real ? limits.y_hi[k] : 0.0f;
    padded.limits.at_lo[i] = real ? limits.at_lo[k] : 0.0f;
    padded.limits.at_hi[i] = real ? limits.at_hi[k] : 0.0f;
  }
}

MIXER_FP_STRICT_END
}  // namespace mixer
