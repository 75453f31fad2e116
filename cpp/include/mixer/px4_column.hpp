// PX4's desaturation, its per-column setup (docs/mixer.md sections 3 and 3.1): each mix
// column prepared once per (tables, config) with the bounds that compute_desaturation_gain
// compares against, so that the per-cycle steps (px4_desaturate.hpp) need one subtraction and
// one division per term and no select. px4 and px4-ca (PX4's control allocator) differ only
// in the two settings make_px4_column() and px4_yaw_limit() take. Limits are output_min /
// output_max (0, 1 as PX4 has them), normalized thrust.
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdint>

#include "mixer/axis_index.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/tables.hpp"
#include "mixer/types.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// |v_i| below this is skipped by the gain computation: FLT_EPSILON for px4, and px4-ca
// (weak actuators would make large gains; section 3.1).
inline constexpr float kPx4MinEntry = FLT_EPSILON;
inline constexpr float kPx4CaMinEntry = 0.2f;

// Where a motor's x needs no work, for the scalar path (px4_scalar.hpp): x whose bit
// pattern b has b - base <= span (unsigned) is a float inside [lo, hi]. There both gain
// terms of desaturation have the signs that min(0, ...) and max(0, ...) ignore (see below),
// so the motor adds none, and the final clip, clamp_value(x, lo, hi), is x itself. The
// positive floats of [lo, hi] are one range of patterns: from bits(lo) if lo >= +0, from +0
// if lo < 0, from the smallest positive if lo is -0 (clamp_value(+0, -0, hi) is -0); a
// negative x wraps above the span. So for lo < 0 a negative x takes the full computation
// (exact, only slower); for hi < 0 no x is inside (base is a NaN pattern, x is never NaN).
// A motor that desaturation skips (|v| < min_entry) is inside for every x: for finite x its
// terms have the ignored signs (x is finite: checked_tables.hpp bounds the mix). One window
// serves all motors: the intersection of theirs (a motor outside it is only not skipped).
struct Px4Window {
  std::uint32_t base = 0u;
  std::uint32_t span = 0u;
};

constexpr Px4Window make_px4_window(float lo, float hi, bool usable = true) {
  const auto lo_bits = __builtin_bit_cast(std::uint32_t, lo);
  const auto hi_bits = __builtin_bit_cast(std::uint32_t, hi);
  const std::uint32_t first =
      (lo_bits >> 31) == 0u ? lo_bits : (lo_bits == 0x80000000u ? 1u : 0u);
  if (!usable) return {0u, 0xffffffffu};
  if (!(lo <= hi) || (hi_bits >> 31) != 0u || hi_bits < first) return {0xffffffffu, 0u};
  return {first, hi_bits - first};
}

// The patterns inside both a and b (each one range [base, base + span], which never wraps).
constexpr Px4Window intersect(const Px4Window& a, const Px4Window& b) {
  const std::uint32_t first = a.base > b.base ? a.base : b.base;
  const std::uint32_t a_last = a.base + a.span;
  const std::uint32_t b_last = b.base + b.span;
  const std::uint32_t last = a_last < b_last ? a_last : b_last;
  return first <= last ? Px4Window{first, last - first} : Px4Window{0xffffffffu, 0u};
}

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
  Px4Window window{0u, 0xffffffffu};      // [lo, hi] and [lo, hi_yaw] (px4_yaw_limit) of
  Px4Window window_yaw{0u, 0xffffffffu};  // every motor, as bits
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
    column.window = intersect(column.window, make_px4_window(lo[i], hi[i], usable));
    column.window_yaw = intersect(column.window_yaw, make_px4_window(lo[i], hi_yaw, usable));
  }
  return column;
}

// PX4's sequence for one airmode as a list of steps on table columns (Px4Step), worked out
// once per (tables, config) for the scalar path (px4_scalar.hpp): x = sum of d_j col(j) in
// PX4's order (roll, pitch, x, y, thrust, and yaw in airmode 2), then the desaturations;
// in airmodes 0 and 1 mix_yaw adds yaw after them. Absent axes have no step.
enum class Px4StepKind : std::uint8_t { Add, Desaturate, Reduce, DesaturateYaw };
struct Px4Step {
  std::int8_t column = 0;
  Px4StepKind kind = Px4StepKind::Add;
};
struct Px4Plan {
  Px4Step step[2 * kMaxAxes + 1] = {};
  int count = 0;
};

template <int M>
constexpr Px4Plan make_px4_plan(const AxisIndex<M>& index, Airmode airmode) {
  Px4Plan plan{};
  auto put = [&plan, &index](Axis axis, Px4StepKind kind) {
    const std::int8_t j = index.column[static_cast<int>(axis)];
    if (j >= 0) plan.step[plan.count++] = Px4Step{j, kind};
  };
  constexpr Axis kSum[] = {Axis::Roll, Axis::Pitch, Axis::ForceX, Axis::ForceY, Axis::Thrust};
  for (Axis axis : kSum) put(axis, Px4StepKind::Add);
  if (airmode == Airmode::RollPitchYaw) {
    put(Axis::Yaw, Px4StepKind::Add);
    put(Axis::Thrust, Px4StepKind::Desaturate);
    put(Axis::Yaw, Px4StepKind::Desaturate);
    return plan;
  }
  if (airmode == Airmode::RollPitch) {
    put(Axis::Thrust, Px4StepKind::Desaturate);
  } else {
    put(Axis::Thrust, Px4StepKind::Reduce);
    for (int a = 0; a < 4; ++a) put(kSum[a], Px4StepKind::Desaturate);
  }
  put(Axis::Yaw, Px4StepKind::Add);
  put(Axis::Yaw, Px4StepKind::DesaturateYaw);
  put(Axis::Thrust, Px4StepKind::Reduce);
  return plan;
}

MIXER_FP_STRICT_END
}  // namespace mixer
