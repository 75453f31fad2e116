// What the prioritized allocator (prioritized.hpp, docs/prioritized.md) derives once per
// table: the group each table row belongs to, the rows it uses, and the null space of the
// effectiveness (null_space.hpp) for the tie-break. Built by prepare_tables().
#pragma once

#include <cstdint>

#include "mixer/fp_strict.hpp"
#include "mixer/null_space.hpp"
#include "mixer/prioritized_start.hpp"
#include "mixer/tables.hpp"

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
};

// columns: the effectiveness by column (dim N x M); axes: the table's (dim M).
template <int N, int M>
PrioritizedTables<N, M> make_prioritized_tables(const float (&columns)[N][M],
                                                const Axis (&axes)[M]) {
  PrioritizedTables<N, M> p{};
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
  return p;
}

MIXER_FP_STRICT_END
}  // namespace mixer
