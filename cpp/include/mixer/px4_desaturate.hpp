// PX4's legacy MultirotorMixer, the per-cycle steps: sequential desaturation (docs/mixer.md
// section 3; PX4 src/lib/mixer/MultirotorMixer, mix_airmode_disabled / _rp / _rpy, mix_yaw,
// minimize_saturation, compute_desaturation_gain) on the columns px4_column.hpp prepares,
// which is also where px4-ca (section 3.1, ControlAllocationSequentialDesaturation) differs.
// Motor outputs are normalized thrust; idle and stopped motors enter only through the final
// clip, done by the caller. All steps are plain loops over the motors (vectorized by GCC at
// -O2, clip.hpp), branch-free per motor; each step has one data-dependent branch
// (desaturate()). The arithmetic is PX4's, float for float (divisions included).
#pragma once

#include "mixer/axis_index.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/px4_column.hpp"
#include "mixer/tables.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// compute_desaturation_gain: min(0, k...) + max(0, k...) over the usable motors' terms k
// (Px4Column). The minimum and maximum are kept in four lanes (one SSE register) and
// reduced at the end: min and max are exact, so the order does not matter.
template <int N>
MIXER_INLINE float desaturation_gain(const float (&v_safe)[N], const float (&x)[N],
                                     const float (&up)[N], const float (&down)[N]) {
#if !defined(__SSE2__)
  // No SIMD (a Cortex-M): one minimum and one maximum in registers, unrolled (min and max
  // are exact: the same floats as the four lanes below).
  float lowest = 0.0f;
  float highest = 0.0f;
  MIXER_UNROLL
  for (int i = 0; i < N; ++i) {
    const float raise = (up[i] - x[i]) / v_safe[i];
    const float lower = (down[i] - x[i]) / v_safe[i];
    highest = raise > highest ? raise : highest;
    lowest = lower < lowest ? lower : lowest;
  }
  return lowest + highest;
#endif
  constexpr int kBlocks = N / 4;
  alignas(16) float k_lo[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  alignas(16) float k_hi[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  for (int b = 0; b < kBlocks; ++b) {
    for (int l = 0; l < 4; ++l) {
      const int i = 4 * b + l;
      const float raise = (up[i] - x[i]) / v_safe[i];
      const float lower = (down[i] - x[i]) / v_safe[i];
      k_hi[l] = raise > k_hi[l] ? raise : k_hi[l];
      k_lo[l] = lower < k_lo[l] ? lower : k_lo[l];
    }
  }
  for (int i = 4 * kBlocks; i < N; ++i) {
    const float raise = (up[i] - x[i]) / v_safe[i];
    const float lower = (down[i] - x[i]) / v_safe[i];
    k_hi[i % 4] = raise > k_hi[i % 4] ? raise : k_hi[i % 4];
    k_lo[i % 4] = lower < k_lo[i % 4] ? lower : k_lo[i % 4];
  }
  const float lo01 = k_lo[0] < k_lo[1] ? k_lo[0] : k_lo[1];
  const float lo23 = k_lo[2] < k_lo[3] ? k_lo[2] : k_lo[3];
  const float hi01 = k_hi[0] > k_hi[1] ? k_hi[0] : k_hi[1];
  const float hi23 = k_hi[2] > k_hi[3] ? k_hi[2] : k_hi[3];
  return (lo01 < lo23 ? lo01 : lo23) + (hi01 > hi23 ? hi01 : hi23);
}

// x += k v, dim N.
template <int N>
MIXER_INLINE void add_scaled(float (&x)[N], const float (&v)[N], float k) {
  MIXER_UNROLL_SCALAR
  for (int i = 0; i < N; ++i) {
    x[i] += k * v[i];
  }
}

// minimize_saturation: x += k1 v, then x += (k2 = half the remaining gain) v, which
// balances the saturation when max(x) - min(x) exceeds hi - lo. reduce_only: leave x
// unchanged if k1 > 0. k1 = 0 means x stays and so k2 = 0 too: skipped. (This one branch
// per step stays: skipping the second gain shortens the dependent chain, which costs more
// than the occasional misprediction.) up, down: column.up, .down, or with mix_yaw's raised
// upper limit column.up_yaw, .down_yaw.
template <int N>
MIXER_INLINE_SIMD void desaturate_step(const Px4Column<N>& column, const float (&up)[N],
                                       const float (&down)[N], bool reduce_only, float (&x)[N]) {
  const float k1 = desaturation_gain(column.safe, x, up, down);
  if (k1 == 0.0f || (reduce_only && k1 > 0.0f)) {
    return;
  }
  add_scaled(x, column.v, k1);
  const float k2 = 0.5f * desaturation_gain(column.safe, x, up, down);
  add_scaled(x, column.v, k2);
}

// One step with its settings fixed (one out-of-line copy of the step for all of them on a
// Cortex-M: desaturate_step).
template <bool kReduceOnly, bool kYaw, int N>
MIXER_INLINE void desaturate(const Px4Column<N>& column, float (&x)[N]) {
  desaturate_step(column, kYaw ? column.up_yaw : column.up, kYaw ? column.down_yaw : column.down,
                  kReduceOnly, x);
}

// The prepared column of `axis` (columns: table order, dim M), nullptr if the table lacks it
// (a zero column, which adds and desaturates nothing).
template <int N, int M>
MIXER_INLINE const Px4Column<N>* axis_column(const Px4Column<N> (&columns)[M],
                                             const AxisIndex<M>& index, Axis axis) {
  const int j = index.column[static_cast<int>(axis)];
  return j < 0 ? nullptr : &columns[j];
}

// x += d col(a), and desaturate(col(a), ...), for an axis the table may lack.
template <int N, int M>
MIXER_INLINE void add_axis(float (&x)[N], const Px4Column<N> (&columns)[M],
                           const AxisIndex<M>& index, Axis axis, const float (&demand)[M]) {
  const int j = index.column[static_cast<int>(axis)];
  if (j >= 0) {
    add_scaled(x, columns[j].v, demand[j]);
  }
}

template <bool kReduceOnly, int N>
MIXER_INLINE void desaturate_axis(const Px4Column<N>* column, float (&x)[N]) {
  if (column != nullptr) {
    desaturate<kReduceOnly, false>(*column, x);
  }
}

// columns, demand: table order (dim M; columns dim N, demand in command units), each axis
// looked up where it is used. out: dim N, normalized thrust. The work is done on a local
// copy, which the compiler knows aliases nothing (so that every loop vectorizes without a
// runtime check).
template <int N, int M>
MIXER_INLINE void px4_mix(const Px4Column<N> (&columns)[M], const AxisIndex<M>& index,
                          Airmode airmode, const float (&demand)[M], float (&out)[N]) {
  static_assert(N >= 1 && N <= kMaxRotors, "rotor count must be in [1, 16]");
  const Px4Column<N>* const roll = axis_column(columns, index, Axis::Roll);
  const Px4Column<N>* const pitch = axis_column(columns, index, Axis::Pitch);
  const Px4Column<N>* const yaw = axis_column(columns, index, Axis::Yaw);
  const Px4Column<N>* const fx = axis_column(columns, index, Axis::ForceX);
  const Px4Column<N>* const fy = axis_column(columns, index, Axis::ForceY);
  const Px4Column<N>* const thrust = axis_column(columns, index, Axis::Thrust);
#if defined(__SSE2__)
  alignas(16) float x[N];
#else
  float(&x)[N] = out;  // no vectorizer to reassure: one array less on a Cortex-M's stack
#endif
  for (int i = 0; i < N; ++i) {
    x[i] = 0.0f;
  }
  add_axis(x, columns, index, Axis::Roll, demand);
  add_axis(x, columns, index, Axis::Pitch, demand);
  add_axis(x, columns, index, Axis::ForceX, demand);
  add_axis(x, columns, index, Axis::ForceY, demand);
  add_axis(x, columns, index, Axis::Thrust, demand);
  if (airmode == Airmode::RollPitchYaw) {
    add_axis(x, columns, index, Axis::Yaw, demand);
    desaturate_axis<false>(thrust, x);
    desaturate_axis<false>(yaw, x);
  } else {
    if (airmode == Airmode::RollPitch) {
      desaturate_axis<false>(thrust, x);
    } else {
      desaturate_axis<true>(thrust, x);
      desaturate_axis<false>(roll, x);
      desaturate_axis<false>(pitch, x);
      desaturate_axis<false>(fx, x);
      desaturate_axis<false>(fy, x);
    }
    // mix_yaw: yaw may use yaw_headroom above hi, then thrust is reduced (never raised).
    add_axis(x, columns, index, Axis::Yaw, demand);
    if (yaw != nullptr) {
      desaturate<false, true>(*yaw, x);
    }
    desaturate_axis<true>(thrust, x);
  }
#if defined(__SSE2__)
  for (int i = 0; i < N; ++i) {
    out[i] = x[i];
  }
#endif
}

MIXER_FP_STRICT_END
}  // namespace mixer
