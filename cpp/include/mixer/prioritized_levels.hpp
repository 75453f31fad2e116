// The levels of the prioritized allocator (docs/prioritized.md section 1 and section 3,
// step 4) on the LP that prioritized.hpp loads: each one variable optimized from the
// previous level's basis and then bounded so that its optimum is kept. Before the first
// level and after each one, the rest-at-best exit: the achieved vector with every level
// still to come at its own best (a scale at 1, t at d_t within its bounds) is tried through
// the mix; if P a is inside the limits, every later level is at its optimum and the
// tie-break's distance is 0, so P a is the answer and the remaining LPs are skipped.
#pragma once

#include "mixer/bounded_simplex.hpp"
#include "mixer/config.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/prioritized_tables.hpp"
#include "mixer/simplex_refactor.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {
namespace detail {

template <int N, int M>
using LpSimplex = Simplex<M, N + 4 + M>;  // R = M rows, C = N + 4 columns + M artificials

// What the rest-at-best exit reads; u: its output when it succeeds.
template <int N, int M>
struct RestAtBest {
  const float (&mix_columns)[M][N];
  const PrioritizedTables<N, M>& p;
  const float (&demand)[M];
  const float (&size)[3];
  const float (&lo)[N];
  const float (&hi)[N];
  float (&u)[N];
};

// True (r.u = P a) when P a is inside the limits, a: the fixed levels at their values and
// the others at their best (sigma_g = ub, which is |d_g| until the level fixes it).
template <int N, int M, int C>
bool rest_at_best(const RestAtBest<N, M>& r, const Simplex<M, C>& s) {
  const int t = N + kThrustOffset;
  const float d_t = r.p.thrust >= 0 ? r.demand[r.p.thrust] : 0.0f;
  const float t_best = d_t < s.lb[t] ? s.lb[t] : (d_t > s.ub[t] ? s.ub[t] : d_t);
  float u[N] = {};
  for (int k = 0; k < r.p.rows; ++k) {
    const int j = r.p.lp_column[k];
    const int g = r.p.offset[j];
    const float v = g == kThrustOffset
                        ? t_best
                        : (r.size[g] > 0.0f ? r.demand[j] * (s.ub[N + g] / r.size[g]) : 0.0f);
    for (int i = 0; i < N; ++i) u[i] += r.mix_columns[j][i] * v;
  }
  bool inside = true;
  for (int i = 0; i < N; ++i) inside &= u[i] >= r.lo[i] && u[i] <= r.hi[i];
  for (int i = 0; i < N && inside; ++i) r.u[i] = u[i];
  return inside;
}

// Minimizes (sense = 1) or maximizes (sense = -1) the one variable x[column]. Out of
// line: its cost vector is on the stack only while it runs, not under a level's
// refactorization (simplex_refactor.hpp).
template <int R, int C>
MIXER_NOINLINE bool simplex_optimize(Simplex<R, C>& s, int column, float sense) {
  float cost[C] = {};
  cost[column] = sense;
  return simplex_minimize(s, cost);
}

// Level 3: t as close to d_t as the earlier levels allow, then fixed there.
template <int R, int C>
bool thrust_level(Simplex<R, C>& s, int column, float d_t, bool refine) {
  bool ok = true;
  if (s.x[column] > d_t) {
    s.lb[column] = d_t;
    ok = simplex_optimize(s, column, 1.0f);
  } else if (s.x[column] < d_t) {
    s.ub[column] = d_t;
    ok = simplex_optimize(s, column, -1.0f);
  }
  if (ok) {
    simplex_refactor(s, refine);
    s.lb[column] = s.ub[column] = s.x[column];
  }
  return ok;
}

// Levels 1, 2, 4, 5: a group's scale maximized, then held (reserve: only at min(its
// maximum, r), so that a later level may raise it). In the LP each scale is carried as
// sigma = s |d_g| in [0, |d_g|] (|d_g| = max_j |d_j|: a column of entries up to 1), so that
// a small demand keeps pivots well above rounding; r is in the same units.
template <int R, int C>
bool scale_level(Simplex<R, C>& s, int column, float top, float r, bool refine) {
  if (!simplex_optimize(s, column, -1.0f)) {
    return false;
  }
  simplex_refactor(s, refine);
  float best = s.x[column];
  best = best < 0.0f ? 0.0f : (best > top ? top : best);
  s.lb[column] = best < r ? best : r;
  s.ub[column] = best <= r ? best : s.ub[column];
  return true;
}

// Every level in the configured order (docs/prioritized.md section 1). size: |d_g| per
// scale (0: no demand, no level); r: the yaw reserve in sigma units. done: the
// rest-at-best exit took the answer (rest.u).
template <int N, int M, int C>
bool run_levels(Simplex<M, C>& s, const MixerConfig& config, const RestAtBest<N, M>& rest,
                float d_t, float r, bool& done) {
  // More motors than rows (a null space: 13 to 16 rotors): bases there reach condition 1e4,
  // and the working-precision basic values moved later levels' values by up to 5e-4 (the
  // sizes test); refining them (simplex_refine) costs half the LP's instructions on nfx6,
  // whose square table's bases measured within 1e-6 of float64 without it.
  constexpr bool kRefine = N > M;
  const float(&size)[3] = rest.size;
  bool yaw_seen = false;
  done = rest_at_best(rest, s);
  for (int k = 0; k < 4 && !done; ++k) {
    const Group g = config.order[k];
    if (g == Group::Thrust) {
      const bool reserve = !yaw_seen && config.yaw_reserve > 0.0f && size[kScaleYaw] > 0.0f;
      if (reserve && !scale_level(s, N + kScaleYaw, size[kScaleYaw], r, kRefine)) return false;
      if (rest.p.thrust >= 0 && !thrust_level(s, N + kThrustOffset, d_t, kRefine)) return false;
      done = rest_at_best(rest, s);
      continue;
    }
    yaw_seen |= g == Group::Yaw;
    const int j = g == Group::Attitude ? kScaleAttitude : (g == Group::Yaw ? kScaleYaw : kScaleForce);
    if (size[j] > 0.0f && !scale_level(s, N + j, size[j], size[j], kRefine)) return false;
    done = size[j] > 0.0f && rest_at_best(rest, s);
  }
  return true;
}

// After phase 1: T_hi raised to T_0 when that is higher, the scales with a demand
// released to [0, |d_g|], then every level. False when the budget ran out.
template <int N, int M>
bool optimize_levels(const MixerConfig& config, const RestAtBest<N, M>& rest,
                     LpSimplex<N, M>& s, bool& done) {
  const int t = N + kThrustOffset;
  const float d_t = rest.p.thrust >= 0 ? rest.demand[rest.p.thrust] : 0.0f;
  const float t_hi = d_t + config.budget * (1.0f - d_t);
  const bool ok = s.x[t] > t_hi ? simplex_optimize(s, t, 1.0f) : true;
  s.ub[t] = s.x[t] > t_hi ? s.x[t] : t_hi;
  const float(&size)[3] = rest.size;
  for (int g = 0; g < 3; ++g) s.ub[N + g] = size[g] > 0.0f ? size[g] : s.ub[N + g];
  const float yaw = size[kScaleYaw];
  const float r = config.yaw_reserve < yaw ? config.yaw_reserve : yaw;
  done = false;
  return ok && run_levels(s, config, rest, d_t, r, done);
}

}  // namespace detail
MIXER_FP_STRICT_END
}  // namespace mixer
