// PX4's legacy MultirotorMixer: sequential desaturation (docs/mixer.md section 3; PX4
// src/lib/mixer/MultirotorMixer, mix_airmode_disabled / _rp / _rpy, mix_yaw,
// minimize_saturation, compute_desaturation_gain), and the control allocator's flavour
// (section 3.1, ControlAllocationSequentialDesaturation), which differs only in the two
// settings make_px4_column() and px4_yaw_limit() take. Motor outputs are normalized thrust.
// Limits here are output_min / output_max (0, 1 as PX4 has them); idle and stopped motors
// enter only through the final clip, done by the caller. All steps are coefficient-wise
// and branch-free per motor (vectors.hpp), so saturation patterns cost no mispredictions.
#pragma once

#include <cfloat>
#include <cmath>
#include <initializer_list>

#include "mixer/tables.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

namespace mixer {

// gain() skips motors whose column entry is below this in magnitude: px4, and px4-ca
// (weak actuators would make large gains; section 3.1).
inline constexpr float kPx4MinEntry = FLT_EPSILON;
inline constexpr float kPx4CaMinEntry = 0.2f;

// One mix column prepared for desaturation (dim N): the skipped motors divide by 1 and
// are multiplied by 0 instead, so that the loops stay branch-free.
template <int N>
struct Px4Column {
  MotorVector<N> v;       // the mix column
  MotorVector<N> safe;    // v_i, or 1 where |v_i| < min_entry
  MotorVector<N> usable;  // 1 where |v_i| >= min_entry, else 0
};

// min_entry: kPx4MinEntry or kPx4CaMinEntry.
template <int N>
Px4Column<N> make_px4_column(const MotorVector<N>& v, float min_entry) {
  const auto usable = v.abs() >= min_entry;
  return {v, usable.select(v, 1.0f), usable.select(MotorVector<N>::Ones(), 0.0f)};
}

// mix_yaw's raised upper limit, dim N: hi + headroom (px4) or hi + headroom (hi - lo)
// (px4-ca: a share of the output range). lo, hi: output_min, output_max.
template <int N>
MotorVector<N> px4_yaw_limit(const MotorVector<N>& lo, const MotorVector<N>& hi,
                             float headroom, bool control_allocator) {
  return control_allocator ? MotorVector<N>(hi + headroom * (hi - lo))
                           : MotorVector<N>(hi + headroom);
}

// Columns by Axis value; nullptr where the table lacks the axis (a zero column, which
// adds and desaturates nothing).
template <int N>
struct Px4Columns {
  const Px4Column<N>* column[kMaxAxes];
};

// Per-motor limits of the desaturation, dim N: lo, hi; hi_yaw = hi + yaw_headroom.
template <int N>
struct Px4Limits {
  MotorVector<N> lo;
  MotorVector<N> hi;
  MotorVector<N> hi_yaw;
};

// compute_desaturation_gain: over usable motors, k = (lo - x) / v below lo, (hi - x) / v
// above hi; returns min(0, k...) + max(0, k...). With lo <= hi at most one of the two
// excesses is nonzero, so `excess` is PX4's numerator exactly.
template <int N>
MIXER_INLINE float desaturation_gain(const Px4Column<N>& v, const MotorVector<N>& x,
                                     const MotorVector<N>& lo, const MotorVector<N>& hi) {
  const MotorVector<N> excess = (lo - x).max(0.0f) + (hi - x).min(0.0f);
  float k_min = 0.0f;
  float k_max = 0.0f;
  min_max_with_zero<N>(excess / v.safe * v.usable, k_min, k_max);
  return k_min + k_max;
}

// minimize_saturation: x += k1 v, then x += (k2 = half the remaining gain) v, which
// balances the saturation when max(x) - min(x) exceeds hi - lo. reduce_only: leave x
// unchanged if k1 > 0. k1 = 0 means nothing is saturated, so k2 = 0 too: skipped.
template <int N>
void desaturate(const Px4Column<N>* v, MotorVector<N>& x, const MotorVector<N>& lo,
                const MotorVector<N>& hi, bool reduce_only) {
  if (v == nullptr) {
    return;
  }
  const float k1 = desaturation_gain(*v, x, lo, hi);
  if (k1 == 0.0f || (reduce_only && k1 > 0.0f)) {
    return;
  }
  x += k1 * v->v;
  const float k2 = 0.5f * desaturation_gain(*v, x, lo, hi);
  x += k2 * v->v;
}

template <int N>
void add_scaled(MotorVector<N>& x, const Px4Column<N>* v, float k) {
  if (v != nullptr) {
    x += k * v->v;
  }
}

// demand: dim kMaxAxes, by Axis value (0 for absent axes), command units. Returns x, dim N.
template <int N>
MotorVector<N> px4_mix(const Px4Columns<N>& columns, const float (&demand)[kMaxAxes],
                       Airmode airmode, const Px4Limits<N>& limits) {
  static_assert(N >= 1 && N <= kMaxRotors, "rotor count must be in [1, 16]");
  const auto col = [&columns](Axis a) { return columns.column[static_cast<int>(a)]; };
  const auto d = [&demand](Axis a) { return demand[static_cast<int>(a)]; };
  MotorVector<N> x = MotorVector<N>::Zero();
  for (const Axis a : {Axis::Roll, Axis::Pitch, Axis::ForceX, Axis::ForceY, Axis::Thrust}) {
    add_scaled(x, col(a), d(a));
  }
  const MotorVector<N>& lo = limits.lo;
  const MotorVector<N>& hi = limits.hi;
  if (airmode == Airmode::RollPitchYaw) {
    add_scaled(x, col(Axis::Yaw), d(Axis::Yaw));
    desaturate(col(Axis::Thrust), x, lo, hi, false);
    desaturate(col(Axis::Yaw), x, lo, hi, false);
    return x;
  }
  if (airmode == Airmode::RollPitch) {
    desaturate(col(Axis::Thrust), x, lo, hi, false);
  } else {
    desaturate(col(Axis::Thrust), x, lo, hi, true);
    for (const Axis a : {Axis::Roll, Axis::Pitch, Axis::ForceX, Axis::ForceY}) {
      desaturate(col(a), x, lo, hi, false);
    }
  }
  // mix_yaw: yaw may use yaw_headroom above hi, then thrust is reduced (never raised).
  add_scaled(x, col(Axis::Yaw), d(Axis::Yaw));
  desaturate(col(Axis::Yaw), x, lo, limits.hi_yaw, false);
  desaturate(col(Axis::Thrust), x, lo, hi, true);
  return x;
}

}  // namespace mixer
