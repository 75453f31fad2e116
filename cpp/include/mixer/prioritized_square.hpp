// The prioritized allocator on a square table (E square and E P = I: NFX6, and quad X in a
// group order the flat closed form does not take), docs/prioritized.md section 3. There
// u = P a is the only output that achieves a, and a = A x with x = (sigma_att, sigma_yaw,
// sigma_force, t) (A's columns: the attitude, yaw and force parts of the demand, each over
// its largest |d_j|, and the thrust unit vector), so the motor limits are lo <= C x <= hi
// with C = P A (N x 4, per cycle from P's columns), and every level is an LP in those 4
// variables (square_simplex.hpp) instead of the general one's N + 4. A stopped rotor is a
// fixed row (lo = hi = 0). Where the feasible set is too thin to decide in float32 (no
// zero-torque output, or barely one), it declines and the LP answers (and sets the flags).
#pragma once

#include "mixer/clip.hpp"
#include "mixer/config.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/prioritized_facets.hpp"
#include "mixer/prioritized_tables.hpp"
#include "mixer/square_refresh.hpp"
#include "mixer/square_simplex.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {
namespace detail {

inline constexpr float kSquareThin = 1e-6f;  // a zero-torque thrust interval at most this wide

// C, the bounds, and the start: every scale at 0 and t nonbasic at d_t clamped into
// [T_0, T_1], the thrusts with every group at zero (and into [0, T_hi]); all motor rows
// basic. At T_0 itself (0 without idle floors) every motor row sat on its bound, a vertex
// on which level 1 spent two degenerate pivots per cycle; from inside it spends none.
// size: |d_g| (dim 3). False: no such thrust, or too thin a range of them (the LP decides).
template <int N, int M>
bool square_load(const float (&mix_columns)[M][N], const PrioritizedTables<N, M>& p,
                 const MixerConfig& config, const float (&demand)[M], const float (&lo)[N],
                 const float (&hi)[N], SquareLp<N>& s, float (&size)[3]) {
  for (int r = 0; r < p.rows && r < M; ++r) {  // the used table columns only (no binding padding)
    const int j = p.lp_column[r];
    const float d = square_abs(demand[j]);
    if (p.offset[j] != kThrustOffset && d > size[p.offset[j]]) size[p.offset[j]] = d;
  }
  constexpr int N4 = N / 4 * 4;  // 4 motors at a time, then the rest: 4-wide even at -O2
  alignas(16) float col[4][N] = {};  // C by column: P's columns are contiguous, so are these
  for (int r = 0; r < p.rows && r < M; ++r) {
    const int j = p.lp_column[r], g = p.offset[j];
    const bool thrust = g == kThrustOffset;
    if (!thrust && !(size[g] > 0.0f)) continue;
    const float w = thrust ? 1.0f : demand[j] / size[g];
    for (int i = 0; i < N4; ++i) col[g][i] += mix_columns[j][i] * w;
    for (int i = N4; i < N; ++i) col[g][i] += mix_columns[j][i] * w;
  }
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < 4; ++k) s.c[i][k] = s.t[i][k] = col[k][i];  // t: all x nonbasic
  }
  float t0 = 0.0f, t1 = 1e30f;  // the thrusts with every group at zero
  for (int i = 0; i < N; ++i) {
    const float e = s.c[i][kThrustOffset];
    if (e == 0.0f) {
      if (lo[i] > 0.0f || hi[i] < 0.0f) return false;
      continue;
    }
    const float a = (e > 0.0f ? lo[i] : hi[i]) / e, b = (e > 0.0f ? hi[i] : lo[i]) / e;
    t0 = a > t0 ? a : t0;
    t1 = b < t1 ? b : t1;
  }
  if (!(t1 - t0 > kSquareThin) && !(t1 == t0)) return false;
  const float dt = demand[p.thrust];
  const float t_hi = dt + config.budget * (1.0f - dt);
  for (int g = 0; g < 3; ++g) s.lb[g] = 0.0f, s.ub[g] = size[g];
  s.lb[kThrustOffset] = 0.0f;
  s.ub[kThrustOffset] = t_hi > t0 ? t_hi : t0;  // T_hi raised to T_0
  const float t_top = t1 < s.ub[kThrustOffset] ? t1 : s.ub[kThrustOffset];
  const float ts = dt > t_top ? t_top : (dt > t0 ? dt : t0);
  for (int k = 0; k < 4; ++k) s.v[k] = k == kThrustOffset ? ts : 0.0f, s.non[k] = k;
  for (int k = 0; k < 4; ++k) s.row_of[k] = -1, s.col_of[k] = k;
  for (int i = 0; i < N; ++i) {
    s.lb[4 + i] = lo[i], s.ub[4 + i] = hi[i], s.head[i] = 4 + i;
    s.v[4 + i] = s.c[i][kThrustOffset] * ts;
  }
  return true;
}

// Level "max": the scale at offset g maximized and its optimal face kept (not after the
// last level: nothing reads it). Nonbasic at its bound |d_g|: the optimum, the face g's;
// fixed already (the yaw reserve's level): nothing to do, only degenerate pivots.
template <int N>
bool square_max(SquareLp<N>& s, int g, bool last) {
  if (s.lb[g] == s.ub[g]) return true;
  if (!(s.v[g] == s.ub[g] && s.row_of[g] < 0)) {  // not nonbasic on its bound already
    if (!square_optimize(s, g, 1.0f) || !square_refresh(s, !last)) return false;
    if (!last) square_fix(s, g);
  }
  s.lb[g] = s.ub[g] = s.v[g];
  return true;
}

// The yaw reserve: sigma_yaw >= min(max, r), r = min(|d_yaw|, R) (s_yaw >= min(1, R/|d_yaw|)).
template <int N>
bool square_reserve(SquareLp<N>& s, float r) {
  if (!square_optimize(s, kScaleYaw, 1.0f) || !square_refresh(s)) return false;
  const float best = s.v[kScaleYaw];
  if (best > r) {
    s.lb[kScaleYaw] = r;
    return true;
  }
  square_fix(s, kScaleYaw);
  s.lb[kScaleYaw] = s.ub[kScaleYaw] = best;
  return true;
}

// The thrust level: t as close to d_t as the levels before allow, then fixed there.
template <int N>
bool square_thrust(SquareLp<N>& s, float dt, bool last) {
  constexpr int t = kThrustOffset;
  const float sense = s.v[t] > dt ? -1.0f : 1.0f;
  if (s.v[t] != dt) {
    (sense < 0.0f ? s.lb[t] : s.ub[t]) = dt;
    if (!square_optimize(s, t, sense) || !square_refresh(s, !last)) return false;
    if (!last) square_fix(s, t);
  }
  s.lb[t] = s.ub[t] = s.v[t];
  return true;
}

// The levels in config.order (reference_prioritized.level_plan): a group without demand is
// skipped, the yaw reserve sits just before thrust when yaw comes after it.
template <int N>
bool square_levels(SquareLp<N>& s, const MixerConfig& config, const float (&size)[3],
                   float dt) {
  int yaw_at = 0, last = 0;  // last: the last level that runs
  for (int k = 0; k < 4; ++k) {
    const Group group = config.order[k];
    yaw_at = group == Group::Yaw ? k : yaw_at;
    const int g = group == Group::Attitude ? kScaleAttitude
                                           : (group == Group::Yaw ? kScaleYaw : kScaleForce);
    last = group == Group::Thrust || size[g] > 0.0f ? k : last;
  }
  for (int k = 0; k < 4; ++k) {
    const Group group = config.order[k];
    if (group == Group::Thrust) {
      const float r = config.yaw_reserve < size[kScaleYaw] ? config.yaw_reserve
                                                            : size[kScaleYaw];
      if (yaw_at > k && config.yaw_reserve > 0.0f && size[kScaleYaw] > 0.0f &&
          !square_reserve(s, r)) {
        return false;
      }
      if (!square_thrust(s, dt, k == last)) return false;
      continue;
    }
    const int g = group == Group::Attitude ? kScaleAttitude
                                           : (group == Group::Yaw ? kScaleYaw : kScaleForce);
    if (size[g] > 0.0f && !square_max(s, g, k == last)) return false;
  }
  return true;
}

}  // namespace detail

// The square table's optimum into x (dim N); false (x untouched) where this path does not
// apply or declines: the flat closed form (facet_mix) or the LP answers then.
template <int N, int M>
MIXER_NOINLINE bool square_mix(const float (&mix_columns)[M][N], const PrioritizedTables<N, M>& p,
                               const MixerConfig& config, const float (&demand)[M],
                               const float (&lo)[N], const float (&hi)[N], float (&x)[N]) {
  if (N > M || p.rows != N || !p.right_inverse || p.thrust < 0) return false;
  if (p.facets.ready && facet_order(config)) return false;  // the flat closed form's
  detail::SquareLp<N> s;
  float size[3] = {0.0f, 0.0f, 0.0f};
  if (!detail::square_load(mix_columns, p, config, demand, lo, hi, s, size) ||
      !detail::square_levels(s, config, size, demand[p.thrust])) {
    return false;
  }
  for (int i = 0; i < N; ++i) x[i] = clamp_value(s.v[4 + i], lo[i], hi[i]);
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
