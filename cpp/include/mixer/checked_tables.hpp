// Start-up check of a table set (docs/mixer.md section 1) through MIXER_ENSURE: the mixer
// works on checked copies, so a corrupt table cannot make it run into undefined or
// non-finite arithmetic. Fallbacks: a non-finite entry becomes 0, limits are clamped to
// [-1, 1] with output_min <= output_max, an unknown or repeated axis is ignored.
#pragma once

#include <Eigen/Core>

#include "mixer/config.hpp"
#include "mixer/ensure.hpp"
#include "mixer/tables.hpp"

namespace mixer {

// The parts of MixerTables that the arithmetic reads, as checked copies.
template <int N, int M>
struct CheckedTables {
  Eigen::Matrix<float, N, M> mix;            // command units -> normalized thrust
  Eigen::Matrix<float, M, N> effectiveness;  // normalized thrust -> command units
  float output_min[N];                       // in [-1, 1]
  float output_max[N];                       // in [output_min, 1]
};

namespace detail {

inline float finite_or_zero(float value, bool& valid) {
  const bool finite = is_finite(value);
  valid &= finite;
  return finite ? value : 0.0f;
}

}  // namespace detail

// Fills `checked` from `tables`; false (after MIXER_ENSURE reported it) if anything was
// replaced or an axis entry is unknown or repeated.
template <int N, int M>
bool check_tables(const MixerTables<N, M>& tables, CheckedTables<N, M>& checked) {
  bool finite = true;
  bool limits = true;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < M; ++j) {
      checked.mix(i, j) = detail::finite_or_zero(tables.mix[i][j], finite);
      checked.effectiveness(j, i) = detail::finite_or_zero(tables.effectiveness[j][i], finite);
    }
    float lo = detail::finite_or_zero(tables.output_min[i], finite);
    float hi = detail::finite_or_zero(tables.output_max[i], finite);
    limits &= -1.0f <= lo && lo <= hi && hi <= 1.0f;
    lo = lo < -1.0f ? -1.0f : (lo > 1.0f ? 1.0f : lo);
    hi = hi < lo ? lo : (hi > 1.0f ? 1.0f : hi);
    checked.output_min[i] = lo;
    checked.output_max[i] = hi;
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
  return ok_finite && ok_limits && ok_axes;
}

}  // namespace mixer
