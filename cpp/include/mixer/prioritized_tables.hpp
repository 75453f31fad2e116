// What the prioritized allocator (prioritized.hpp, docs/prioritized.md) derives once per
// table: the group each table row belongs to, the rows it uses, and the null space of the
// effectiveness (null_space.hpp) for the tie-break. Built by prepare_config() (at compile
// time for a constexpr Mixer: every set-up function here is constexpr).
#pragma once

#include <cstdint>

#include "mixer/fp_strict.hpp"
#include "mixer/null_space.hpp"
#include "mixer/prioritized_start.hpp"
#include "mixer/tables.hpp"
#include "mixer/zonotope.hpp"
#include "mixer/zonotope_bounds.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// LP variable offsets after the N motor outputs: the three scales, then the thrust t.
inline constexpr int kScaleAttitude = 0;
inline constexpr int kScaleYaw = 1;
inline constexpr int kScaleForce = 2;
inline constexpr int kThrustOffset = 3;

template <int N, int M>
struct PrioritizedTables {
  // Per table column: kScale* of its group, kThrustOffset for thrust. A column whose
  // effectiveness row is zero (no motor makes it: the binding's padding) is not an LP row.
  std::int8_t offset[M];
  std::int8_t lp_column[M];  // table column of each LP row
  int rows = 0;              // LP rows (used table columns)
  int thrust = -1;           // table column of thrust, -1 if absent
  int yaw = -1;              // table column of yaw, -1 if absent
  NullSpace<N> null_space;
  CrashBasis<M, N + 4> start;  // the stored feasible start (prioritized_start.hpp)
  ZonotopeFacets<N> facets;    // the closed form's slabs (zonotope.hpp), limits set apart
  bool right_inverse = false;  // E P = I on the used rows: P a* achieves a*
};

// columns: the effectiveness by column (dim N x M); axes: the table's (dim M).
// Into p, in place (no temporary of its size on the stack).
template <int N, int M>
constexpr void make_prioritized_tables(const float (&columns)[N][M],
                                       const float (&mix_columns)[M][N], const Axis (&axes)[M],
                                       PrioritizedTables<N, M>& p) {
  p.rows = 0;
  p.thrust = p.yaw = -1;
  for (int j = 0; j < M; ++j) {
    const Axis a = axes[j];
    const bool attitude = a == Axis::Roll || a == Axis::Pitch;
    const bool force = a == Axis::ForceX || a == Axis::ForceY;
    p.offset[j] = static_cast<std::int8_t>(
        attitude ? kScaleAttitude
                 : (a == Axis::Yaw ? kScaleYaw : (force ? kScaleForce : kThrustOffset)));
    p.thrust = a == Axis::Thrust && p.thrust < 0 ? j : p.thrust;
    p.yaw = a == Axis::Yaw && p.yaw < 0 ? j : p.yaw;
    bool nonzero = false;
    for (int i = 0; i < N; ++i) {
      nonzero |= columns[i][j] != 0.0f;
    }
    const bool used = nonzero && static_cast<int>(a) < kMaxAxes;  // unknown axis: no row
    if (used) {
      p.lp_column[p.rows++] = static_cast<std::int8_t>(j);
    }
  }
  p.null_space = make_null_space<N, M>(columns);
  float a[M][N + 4] = {};  // the LP rows without the scale columns (prioritized.hpp)
  int thrust_row = -1;
  for (int r = 0; r < p.rows; ++r) {
    const int j = p.lp_column[r];
    for (int i = 0; i < N; ++i) a[r][i] = columns[i][j];
    thrust_row = p.offset[j] == kThrustOffset ? r : thrust_row;
    a[r][N + kThrustOffset] = p.offset[j] == kThrustOffset ? -1.0f : 0.0f;
  }
  p.start = make_crash_basis(a, p.rows, thrust_row, N + kThrustOffset, N);
  make_zonotope_facets<N, M>(columns, mix_columns, axes, p.facets);
}

// Whether E P = I on the LP rows to kRightInverse (the generator's tables: P = pinv(E)),
// and the closed form's bounds for the limits lo, hi (dim N); prepare_config() calls it.
inline constexpr float kRightInverse = 1e-5f;
template <int N, int M>
constexpr void set_prioritized_limits(PrioritizedTables<N, M>& p,
                                      const float (&mix_columns)[M][N],
                                      const float (&columns)[N][M], const float (&lo)[N],
                                      const float (&hi)[N]) {
  bool identity = true;
  for (int r = 0; r < p.rows; ++r) {
    for (int c = 0; c < p.rows; ++c) {
      float sum = r == c ? -1.0f : 0.0f;
      const int row = p.lp_column[r], column = p.lp_column[c];
      for (int i = 0; i < N; ++i) sum += columns[i][row] * mix_columns[column][i];
      identity &= sum < kRightInverse && sum > -kRightInverse;
    }
  }
  p.right_inverse = identity;
  if (p.facets.ready) set_zonotope_limits(p.facets, lo, hi);
}

MIXER_FP_STRICT_END
}  // namespace mixer
