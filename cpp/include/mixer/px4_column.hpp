// PX4's desaturation, its per-column setup (docs/mixer.md sections 3 and 3.1): each mix
// column prepared once per (tables, config) with the bounds that compute_desaturation_gain
// compares against, so that the per-cycle steps (px4_desaturate.hpp) need one subtraction and
// one division per term and no select. px4 and px4-ca (PX4's control allocator) differ only
// in the two settings make_px4_column() and px4_yaw_limit() take. Limits are output_min /
// output_max (0, 1 as PX4 has them), normalized thrust.
#pragma once

#include <cfloat>
#include <cmath>

#include "mixer/fp_strict.hpp"
#include "mixer/tables.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// |v_i| below this is skipped by the gain computation: FLT_EPSILON for px4, and px4-ca
// (weak actuators would make large gains; section 3.1).
inline constexpr float kPx4MinEntry = FLT_EPSILON;
inline constexpr float kPx4CaMinEntry = 0.2f;

// One mix column prepared for desaturation (dim N), with the gain bounds of the steps that
// use it. For a usable motor (|v_i| >= min_entry) PX4's gain term is (lo - x) / v when x is
// below lo and (hi - x) / v when above hi, else none. With v > 0 the first is positive and
// the second negative, with v < 0 the other way round; and when x is inside [lo, hi], (lo -
// x) / v and (hi - x) / v have the sign that min(0, ...) or max(0, ...) ignores. So
// k_max = max(0, (up_i - x_i) / v_i...) and k_min = min(0, (down_i - x_i) / v_i...) with
// up = lo, down = hi for v > 0 (up = hi, down = lo for v < 0) give exactly PX4's floats, with
// one subtraction and one division per term and no select in the loop. A skipped motor gets
// up = -FLT_MAX, down = FLT_MAX and divisor 1: its terms have the ignored signs.
template <int N>
struct Px4Column {
  alignas(16) float v[N] = {};         // the mix column
  alignas(16) float safe[N] = {};      // v_i, or 1 where skipped (the divisor)
  alignas(16) float up[N] = {};        // the bound whose excess raises the gain (see above)
  alignas(16) float down[N] = {};      // the bound whose excess lowers it
  alignas(16) float up_yaw[N] = {};    // the same with mix_yaw's raised upper limit
  alignas(16) float down_yaw[N] = {};  // (px4_yaw_limit)
};

// mix_yaw's raised upper limit of one motor: hi + headroom (px4) or hi + headroom (hi - lo)
// (px4-ca: a share of the output range). lo, hi: output_min, output_max.
constexpr float px4_yaw_limit(float lo, float hi, float headroom, bool control_allocator) {
  return control_allocator ? hi + headroom * (hi - lo) : hi + headroom;
}

// v: the mix column, lo, hi: output_min, output_max (dim N); min_entry: kPx4MinEntry or
// kPx4CaMinEntry.
template <int N>
constexpr Px4Column<N> make_px4_column(const float (&v)[N], const float (&lo)[N],
                                       const float (&hi)[N], float min_entry, float headroom,
                                       bool control_allocator) {
  Px4Column<N> column{};
  for (int i = 0; i < N; ++i) {
    const bool usable = std::fabs(v[i]) >= min_entry;
    const bool positive = v[i] > 0.0f;
    const float hi_yaw = px4_yaw_limit(lo[i], hi[i], headroom, control_allocator);
    column.v[i] = v[i];
    column.safe[i] = usable ? v[i] : 1.0f;
    column.up[i] = !usable ? -FLT_MAX : (positive ? lo[i] : hi[i]);
    column.down[i] = !usable ? FLT_MAX : (positive ? hi[i] : lo[i]);
    column.up_yaw[i] = !usable ? -FLT_MAX : (positive ? lo[i] : hi_yaw);
    column.down_yaw[i] = !usable ? FLT_MAX : (positive ? hi_yaw : lo[i]);
  }
  return column;
}

// The prepared columns (table order) by Axis value; nullptr where the table lacks the axis
// (a zero column, which adds and desaturates nothing).
template <int N>
struct Px4Columns {
  const Px4Column<N>* column[kMaxAxes];
};

MIXER_FP_STRICT_END
}  // namespace mixer
