// The prioritized allocator (docs/prioritized.md): the exact lexicographic optimum over the
// motor outputs, as the numpy reference python/mixer_py/mixer/reference_prioritized.py.
// One LP over z = [u (N), s_att, s_yaw, s_force, t] with the rows E u - d_g s_g = 0 (a
// non-thrust axis of group g) and E_t u - t = 0, bounds lo <= u <= hi, 0 <= s <= 1,
// 0 <= t <= T_hi; phase 1 (simplex_start.hpp) holds every scale at 0, which decides
// kFlagAllocationInfeasible and gives T_0; each level then minimizes or maximizes one
// variable from the previous level's basis and moves that variable's bounds to keep its
// optimum; the tie-break (least_distance.hpp) picks the output nearest P a*. Closed form
// first: a demand whose mix P d is inside the limits is its own answer. Normalized thrust,
// before the output stage; no heap; at most kPrioritizedIterationCap iterations per cycle.
#pragma once

#include <cstdint>

#include "mixer/bounded_simplex.hpp"
#include "mixer/config.hpp"
#include "mixer/facet_mix.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/least_distance.hpp"
#include "mixer/prioritized_levels.hpp"
#include "mixer/prioritized_square.hpp"
#include "mixer/prioritized_start.hpp"
#include "mixer/prioritized_tables.hpp"
#include "mixer/simplex_refactor.hpp"
#include "mixer/simplex_start.hpp"
#include "mixer/tiebreak_polish.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// Pivots, bound flips and tie-break steps per cycle (the reference's ITERATION_CAP_PER_CYCLE).
inline constexpr int kPrioritizedIterationCap = 96;

template <int N>
struct PrioritizedOutput {
  alignas(16) float x[N];  // motor outputs, normalized thrust, inside [lo, hi]
  std::uint32_t flags;     // kFlagAllocationInfeasible, kFlagIterationCap
};

namespace detail {

// The LP of one cycle, before phase 1 (the header comment): the used table rows, every
// scale with a demand held at 0 (its size |d_g| > 0) and the others at 1 (a zero column),
// motors at lo, t in [0, t_max] above any thrust the motors make. size: dim 3.
template <int N, int M>
void load_lp(const float (&effectiveness_columns)[N][M], const PrioritizedTables<N, M>& p,
             const float (&demand)[M], const float (&lo)[N], const float (&hi)[N],
             LpSimplex<N, M>& s, float (&size)[3]) {
  for (int j = 0; j < M; ++j) {  // |d_g|: the largest |d_j| of the group
    const float d = demand[j] < 0.0f ? -demand[j] : demand[j];
    if (p.offset[j] != kThrustOffset && d > size[p.offset[j]]) size[p.offset[j]] = d;
  }
  float t_max = 1.0f;
  s.e = effectiveness_columns;  // what A is rebuilt from (Simplex::e)
  s.motors = N;
  for (int r = 0; r < s.rows; ++r) {
    const int j = p.lp_column[r];
    for (int c = 0; c < N + 4; ++c) s.t[r][c] = 0.0f;
    for (int i = 0; i < N; ++i) s.t[r][i] = effectiveness_columns[i][j];
    const bool thrust = p.offset[j] == kThrustOffset;
    const float g = thrust ? 1.0f : size[p.offset[j]];
    s.e_column[r] = static_cast<std::int8_t>(j);
    s.at[r] = static_cast<std::int8_t>(N + p.offset[j]);
    s.value[r] = thrust ? -1.0f : (g > 0.0f ? -demand[j] / g : 0.0f);
    s.t[r][N + p.offset[j]] = s.value[r];
    for (int i = 0; i < N && thrust; ++i) {
      const float e = effectiveness_columns[i][j];
      t_max += e * lo[i] > e * hi[i] ? e * lo[i] : e * hi[i];
    }
  }
  for (int i = 0; i < N; ++i) s.lb[i] = lo[i], s.ub[i] = hi[i];
  for (int g = 0; g < 3; ++g) s.lb[N + g] = s.ub[N + g] = size[g] > 0.0f ? 0.0f : 1.0f;
  s.lb[N + kThrustOffset] = 0.0f;
  s.ub[N + kThrustOffset] = t_max;
  for (int c = 0; c < N + 4; ++c) s.x[c] = s.lb[c];
}

// target = P (E u): the mix of what u achieves (dim N).
template <int N, int M>
void mix_of_achieved(const float (&mix_columns)[M][N], const float (&effectiveness_columns)[N][M],
                     const float (&u)[N], float (&target)[N]) {
  for (int i = 0; i < N; ++i) target[i] = 0.0f;
  for (int j = 0; j < M; ++j) {
    float a = 0.0f;
    for (int i = 0; i < N; ++i) a += effectiveness_columns[i][j] * u[i];
    for (int i = 0; i < N; ++i) target[i] += mix_columns[j][i] * a;
  }
}

}  // namespace detail

namespace detail {

// What the LP's phase 1 and levels leave for the tie-break.
struct LpLevels {
  int left;       // iterations left in the cycle's budget
  bool ok;        // no level ran out of the budget
  bool finished;  // out is the answer: no tie-break (phase 1 failed, or rest at best)
};

// Phase 1 and the levels (steps 2-4 of docs/prioritized.md section 3): u, the last basis'
// motors inside [lo, hi]. Out of line, as facet_mix is: the tableau is gone from the stack
// before the tie-break's work area is on it.
template <int N, int M>
MIXER_NOINLINE LpLevels lp_levels(const float (&mix_columns)[M][N],
                                  const float (&effectiveness_columns)[N][M],
                                  const PrioritizedTables<N, M>& p, const MixerConfig& config,
                                  const float (&demand)[M], const float (&lo)[N],
                                  const float (&hi)[N], PrioritizedOutput<N>& out,
                                  float (&u)[N]) {
  LpSimplex<N, M> s;
  s.rows = p.rows;
  s.left = kPrioritizedIterationCap;
  float size[3] = {0.0f, 0.0f, 0.0f};
  load_lp(effectiveness_columns, p, demand, lo, hi, s, size);
  const bool crashed = crash_start(p.start, s, N, 3);
  const SimplexStart start = crashed ? SimplexStart::Feasible : simplex_start(s, N + 4);
  if (start != SimplexStart::Feasible) {
    out.flags = start == SimplexStart::Infeasible ? kFlagAllocationInfeasible : kFlagIterationCap;
    return {0, false, true};  // the clip output
  }
  bool done = false;
  const RestAtBest<N, M> rest{mix_columns, p, demand, size, lo, hi, u};
  const bool ok = optimize_levels(config, rest, s, done);
  if (done) {
    for (int i = 0; i < N; ++i) out.x[i] = u[i];
    return {0, ok, true};  // P a* inside the limits: the tie-break's answer
  }
  simplex_refine(s);  // the last basis' values from A itself (simplex_refactor.hpp)
  for (int i = 0; i < N; ++i) u[i] = s.x[i] > lo[i] ? (s.x[i] < hi[i] ? s.x[i] : hi[i]) : lo[i];
  return {s.left, ok, false};
}

// The LP's tie-break (step 5) from the levels' u into out. Out of line: its frame and
// lp_levels' are on the stack one at a time.
template <int N, int M>
MIXER_NOINLINE void lp_tiebreak(const float (&mix_columns)[M][N],
                                const float (&effectiveness_columns)[N][M],
                                const PrioritizedTables<N, M>& p, const float (&lo)[N],
                                const float (&hi)[N], const LpLevels& levels, float (&u)[N],
                                PrioritizedOutput<N>& out) {
  float target[N];
  mix_of_achieved(mix_columns, effectiveness_columns, u, target);
  float u0[N];
  for (int i = 0; i < N; ++i) u0[i] = u[i];
  const int left = least_distance_tiebreak(p.null_space, target, lo, hi, u, levels.left);
  if (left > 0 && p.null_space.k > 0) {
    polish_tiebreak(effectiveness_columns, p, u0, target, lo, hi, u);
  }
  for (int i = 0; i < N; ++i) out.x[i] = u[i];
  out.flags = levels.ok && left > 0 ? 0u : kFlagIterationCap;
}

// The LP (steps 2-5 of docs/prioritized.md section 3) into out (holding the clip output).
// Out of line, as facet_mix is: the stack holds one of their frames at a time.
template <int N, int M>
MIXER_NOINLINE void lp_prioritized(const float (&mix_columns)[M][N],
                                   const float (&effectiveness_columns)[N][M],
                                   const PrioritizedTables<N, M>& p, const MixerConfig& config,
                                   const float (&demand)[M], const float (&lo)[N],
                                   const float (&hi)[N], PrioritizedOutput<N>& out) {
  float u[N];
  const LpLevels levels =
      lp_levels(mix_columns, effectiveness_columns, p, config, demand, lo, hi, out, u);
  if (!levels.finished) lp_tiebreak(mix_columns, effectiveness_columns, p, lo, hi, levels, u, out);
}

}  // namespace detail

// mix_columns, effectiveness_columns: the tables by column; demand: dim M (sanitized,
// clamped); lo, hi: dim N, normalized thrust (stopped motors 0, 0).
template <int N, int M>
MIXER_NOINLINE PrioritizedOutput<N> prioritized_mix(
    const float (&mix_columns)[M][N], const float (&effectiveness_columns)[N][M],
    const PrioritizedTables<N, M>& p, const MixerConfig& config, const float (&demand)[M],
    const float (&lo)[N], const float (&hi)[N]) {
  PrioritizedOutput<N> out;
  out.flags = 0u;
  // P d, axis by axis: loops over a multiple of 4 motors, then the rest, so that the
  // compiler makes the first 4-wide even at -O2 (the same floats either way)
  constexpr int N4 = N / 4 * 4;
  alignas(16) float sum[N] = {};
  for (int j = 0; j < M; ++j) {
    for (int i = 0; i < N4; ++i) sum[i] += mix_columns[j][i] * demand[j];
    for (int i = N4; i < N; ++i) sum[i] += mix_columns[j][i] * demand[j];
  }
  const unsigned outside = detail::outside_motors<N>(sum, lo, hi);
  detail::clamp_motors(sum, lo, hi, out.x);  // the clip output, the LP's fallback
  if (outside == 0u || p.rows == 0) return out;
  if (square_mix(mix_columns, p, config, demand, lo, hi, out.x)) return out;  // E square
  if (!facet_mix(p, config, demand, lo, hi, kPrioritizedIterationCap, out.x)) {
    detail::lp_prioritized(mix_columns, effectiveness_columns, p, config, demand, lo, hi, out);
  }
  return out;  // flat tables: the closed form's (prioritized_facets.hpp), else the LP's
}

MIXER_FP_STRICT_END
}  // namespace mixer
