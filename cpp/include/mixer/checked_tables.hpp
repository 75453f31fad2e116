// Start-up check of a table set (docs/mixer.md section 1) through MIXER_ENSURE: the mixer
// works on checked copies, so a corrupt table cannot make it run into undefined or
// non-finite arithmetic. Fallbacks: a non-finite entry becomes 0, a row whose |entries| sum
// to more than kMaxRowSum becomes 0 (its products could overflow float32), limits are
// clamped to [-1, 1] with output_min <= output_max, an unknown or repeated axis is ignored;
// an all-zero mix and a zero or non-finite scale are reported (the arithmetic reads neither).
#pragma once

#include <cfloat>
#include <cmath>

#include "mixer/config.hpp"
#include "mixer/ensure.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/tables.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// Bound on the sum of |entries| of a mix row (times a demand in [-1, 1]) and of an
// effectiveness row (times thrusts in [-1, 1]): every partial sum of those products, and
// the unallocated demand - achieved, then stays below FLT_MAX (tables/cpp_limits.py).
inline constexpr float kMaxRowSum = FLT_MAX / 4.0f;

// The parts of MixerTables that the arithmetic reads, as checked copies.
template <int N, int M>
struct CheckedTables {
  float mix[N][M] = {};            // command units -> normalized thrust
  float effectiveness[M][N] = {};  // normalized thrust -> command units
  float output_min[N] = {};        // in [-1, 1]
  float output_max[N] = {};        // in [output_min, 1]
};

namespace detail {

constexpr float finite_or_zero(float value, bool& valid) {
  const bool finite = is_finite(value);
  valid &= finite;
  return finite ? value : 0.0f;
}

// Zeroes every row of `m` (dim R x C) whose |entries| sum to more than kMaxRowSum; false if
// any did. The sums run in float: an overflow to inf compares above the bound too. (Plain
// arrays: an Eigen matrix's checked element access would leave a run-time eigen_assert, and
// with it the C library's assert, printf and heap, in a firmware image built without NDEBUG.)
template <int R, int C>
constexpr bool bound_rows(float (&m)[R][C]) {
  bool all = true;
  for (int r = 0; r < R; ++r) {
    float sum = 0.0f;
    for (int k = 0; k < C; ++k) {
      sum += std::fabs(m[r][k]);
    }
    const bool bounded = sum <= kMaxRowSum;
    all &= bounded;
    for (int k = 0; k < C; ++k) {
      m[r][k] = bounded ? m[r][k] : 0.0f;
    }
  }
  return all;
}

}  // namespace detail

// Fills `checked` from `tables`; false (after MIXER_ENSURE reported it) if anything was
// replaced, an axis entry is unknown or repeated, the mix is all zero or a scale is zero.
template <int N, int M>
constexpr bool check_tables(const MixerTables<N, M>& tables, CheckedTables<N, M>& checked) {
  bool finite = true;
  bool limits = true;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < M; ++j) {
      checked.mix[i][j] = detail::finite_or_zero(tables.mix[i][j], finite);
      checked.effectiveness[j][i] = detail::finite_or_zero(tables.effectiveness[j][i], finite);
    }
    float lo = detail::finite_or_zero(tables.output_min[i], finite);
    float hi = detail::finite_or_zero(tables.output_max[i], finite);
    limits &= -1.0f <= lo && lo <= hi && hi <= 1.0f;
    lo = lo < -1.0f ? -1.0f : (lo > 1.0f ? 1.0f : lo);
    hi = hi < lo ? lo : (hi > 1.0f ? 1.0f : hi);
    checked.output_min[i] = lo;
    checked.output_max[i] = hi;
  }
  const bool bounded_mix = detail::bound_rows(checked.mix);
  const bool bounded = detail::bound_rows(checked.effectiveness) && bounded_mix;
  bool any_mix = false;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < M; ++j) {
      any_mix |= checked.mix[i][j] != 0.0f;
    }
  }
  bool scales = true;
  for (int j = 0; j < M; ++j) {
    scales &= is_finite(tables.scales[j]) && tables.scales[j] != 0.0f;
  }
  bool axes = true;
  int seen = 0;
  for (int j = 0; j < M; ++j) {
    const int a = static_cast<int>(tables.axes[j]);
    axes &= a >= 0 && a < kMaxAxes && (seen & (1 << a)) == 0;
    seen |= a >= 0 && a < kMaxAxes ? 1 << a : 0;
  }
  const bool ok_finite = MIXER_ENSURE(finite, "table entries must be finite");
  const bool ok_limits = MIXER_ENSURE(limits, "need -1 <= output_min <= output_max <= 1");
  const bool ok_axes = MIXER_ENSURE(axes, "table axes must be known and distinct");
  const bool ok_bounded =
      MIXER_ENSURE(bounded, "each row's sum of |entries| must be at most FLT_MAX / 4");
  const bool ok_mix = MIXER_ENSURE(any_mix, "the mix must not be all zero");
  const bool ok_scales = MIXER_ENSURE(scales, "scales must be finite and non-zero");
  return ok_finite && ok_limits && ok_axes && ok_bounded && ok_mix && ok_scales;
}

MIXER_FP_STRICT_END
}  // namespace mixer
