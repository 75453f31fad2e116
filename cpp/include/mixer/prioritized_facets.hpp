// The prioritized allocator's closed form for flat tables (docs/prioritized.md section 3):
// the levels of the default order (attitude, [yaw reserve], thrust, yaw) as ray casts
// through the slabs of zonotope.hpp, no LP. Each level moves one variable along a ray from
// the point the earlier levels fixed, with the later ones free over their segments; the
// zonotope with those segments as generators bounds the ray by a ratio per slab. Then a*
// is known, and the output is the tie-break's (least_distance.hpp) from u0 = P a* (E P = I:
// P a* achieves a*, and it is the point of that fiber nearest P a*).
#pragma once

#include "mixer/clip.hpp"
#include "mixer/config.hpp"
#include "mixer/facet_fiber.hpp"
#include "mixer/facet_inside.hpp"
#include "mixer/facet_ray.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/least_distance.hpp"
#include "mixer/prioritized_tables.hpp"
#include "mixer/tiebreak_one_row.hpp"
#include "mixer/vectors.hpp"
#include "mixer/zonotope.hpp"
#include "mixer/zonotope_bounds.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// True when the default level order holds for `config` (attitude before thrust before yaw;
// force has no demand in a flat table).
inline bool facet_order(const MixerConfig& config) {
  int at[4] = {};
  for (int k = 0; k < 4; ++k) at[static_cast<int>(config.order[k])] = k;
  return at[static_cast<int>(Group::Attitude)] < at[static_cast<int>(Group::Thrust)] &&
         at[static_cast<int>(Group::Thrust)] < at[static_cast<int>(Group::Yaw)];
}

// What the levels read: the slabs for this cycle's limits, and the mix to try the rest at
// best through (prioritized_levels.hpp's exit: if P a, the later levels at their best, is
// inside the limits, it is the answer).
template <int N, int M>
struct FacetCycle {
  const ZonotopeFacets<N>& z;
  const float* lower;
  const float* upper;
  float t0_lo, t0_hi;  // zonotope_t0's interval for these bounds
  bool square;         // E square (N = 4): no null space
  const float (&lo)[N];
  const float (&hi)[N];
};

// u = P a (a by the axes roll, pitch, yaw, thrust); true when inside the limits.
template <int N, int M>
bool mix_inside(const FacetCycle<N, M>& c, const float (&a)[4], float (&u)[N]) {
  const float(&mix)[4][N] = c.z.mix;
  const float a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3];
  constexpr int N4 = N / 4 * 4;  // a local v (no alias with the tables) and loops over a
  alignas(16) float v[N];        // multiple of 4, then the rest: the first are 4-wide
  for (int i = 0; i < N4; ++i)
    v[i] = mix[0][i] * a0 + mix[1][i] * a1 + mix[2][i] * a2 + mix[3][i] * a3;
  for (int i = N4; i < N; ++i)
    v[i] = mix[0][i] * a0 + mix[1][i] * a1 + mix[2][i] * a2 + mix[3][i] * a3;
  for (int i = 0; i < N; ++i) u[i] = v[i];
  return detail::outside_motors<N>(v, c.lo, c.hi) == 0u;
}

enum class FacetAnswer { Lp, Inside, TieBreak, TieBreakInterior };

// The levels: a*, and u = P a* (Inside: within the limits, the answer; TieBreak: not;
// TieBreakInterior: not, and a* = d inside Z touching no slab, so facet_fiber has no face).
// Lp: no zero-torque output below T_hi's raise (the LP decides the flag). demand: dim M.
template <int N, int M>
FacetAnswer facet_levels(const FacetCycle<N, M>& c, const MixerConfig& config,
                         const float (&demand)[M], float (&a)[4], float (&u)[N]) {
  const ZonotopeFacets<N>& z = c.z;
  const float dr = demand[z.column[0]], dp = demand[z.column[1]];
  const float dy = demand[z.column[2]], dt = demand[z.column[3]];
  const float t0 = c.t0_lo > 0.0f ? c.t0_lo : 0.0f;  // T_0: the least such thrust, >= 0
  if (!(t0 <= c.t0_hi)) return FacetAnswer::Lp;
  float t_hi = dt + config.budget * (1.0f - dt);
  t_hi = t0 > t_hi ? t0 : t_hi;  // raised to T_0
  const float yaw_size = dy < 0.0f ? -dy : dy;
  // |d_att| within a factor sqrt(2), enough for kParallelRay's scale (no root in the cycle)
  const float att_size = (dr < 0.0f ? -dr : dr) + (dp < 0.0f ? -dp : dp);
  const float demand4[4] = {dr, dp, dy, dt};
  // d in Z: a* = d itself. (A square E has Z = P^-1 of the box: d is not, P d being out.)
  bool touching = true;
  if (!c.square && dt >= 0.0f &&
      detail::in_zonotope<15u, false>(z, c.lower, c.upper, demand4, touching)) {
    for (int k = 0; k < 4; ++k) a[k] = demand4[k];
    if (mix_inside(c, a, u)) return FacetAnswer::Inside;
    return touching ? FacetAnswer::TieBreak : FacetAnswer::TieBreakInterior;
  }
  const int* b = z.begin;  // the classes: with e_yaw, E alone, with e_thrust, with both
  float lo, hi;
  // Level 1: lambda = s_att, yaw over [0, d_yaw], thrust over [0, T_hi] free.
  float s_att = 1.0f;
  bool sure = att_size <= 0.0f;  // (d_att, 0, t_mid) surely in Z
  if (!sure) {
    const FacetRay r{{0.0f, 0.0f, 0.0f, 0.0f}, {dr, dp, 0.0f, 0.0f}, att_size, dy, t_hi};
    // s_att = 1 when d_att itself is in every slab (most saturating demands on hex and octa
    // frames give up yaw or thrust, not attitude); else the ratios. First E's slabs (28 of 88
    // on octa_x): (d_att, yaw 0, a thrust in [0, T_hi]: mid-way between the zero-torque ones,
    // where frames have the most attitude) surely in Z is d_att surely in every widened slab
    const float t_mid = 0.5f * (t0 + c.t0_hi), x[4] = {dr, dp, 0.0f, t_mid < t_hi ? t_mid : t_hi};
    sure = detail::in_zonotope<11u, true>(z, c.lower, c.upper, x, touching);
    s_att = sure ? 1.0f : detail::attitude_scale(z, c.lower, c.upper, r);
  }
  const float ar = s_att * dr, ap = s_att * dp;
  const float at_best[4] = {ar, ap, dy, clamp_value(dt, 0.0f, t_hi)};
  // a point that is d itself needs no mix: P d is outside (facet_mix's caller tested it)
  const bool attitude_all = z.mix_exact && ar == dr && ap == dp;
  if (!(attitude_all && at_best[3] == dt) && mix_inside(c, at_best, u)) return FacetAnswer::Inside;
  // Level 2, the yaw reserve: s_yaw up to min(1, R / |d_yaw|) with thrust free.
  float s_yaw_lo = 0.0f;
  if (config.yaw_reserve > 0.0f && yaw_size > 0.0f) {
    const FacetRay r{{ar, ap, 0.0f, 0.0f}, {0.0f, 0.0f, dy, 0.0f}, yaw_size, 0.0f, t_hi};
    detail::LambdaRange range;
    detail::facet_interval<kRollPitch, kYawOnly, false, true, false>(z, c.lower, c.upper, r, b[1],
                                                                      b[2], range);
    detail::facet_interval<kRollPitch, kYawOnly, false, false, false>(z, c.lower, c.upper, r,
                                                                       b[2], b[3], range);
    const float reserve = config.yaw_reserve < yaw_size ? config.yaw_reserve / yaw_size : 1.0f;
    range.read(lo, hi);
    const float best = clamp_value(hi, 0.0f, 1.0f);
    s_yaw_lo = best < reserve ? best : reserve;
  }
  // Level 3: the thrust nearest d_t, yaw over [s_yaw_lo d_yaw, d_yaw] free (as f's yaw plus
  // a segment from it; the class with e_yaw has n_yaw = 0 and reads neither). (a_att, y_res,
  // d_t) surely in Z (a ball around it is) puts d_t inside every slab's ratios by far more
  // than their rounding: t = d_t bit for bit, from E's slabs alone (7 groups of 14 on octa_x).
  const float y_res = s_yaw_lo * dy, x3[4] = {ar, ap, y_res, dt};
  float t = dt;
  sure = (detail::kSureThrust || sure) && dt >= 0.0f && dt <= t_hi;  // else the clamps decide
  if (!(sure && detail::in_zonotope<15u, true>(z, c.lower, c.upper, x3, touching))) {
    const FacetRay rt{{ar, ap, y_res, 0.0f}, {0.0f, 0.0f, 0.0f, 1.0f}, 1.0f, dy - y_res, 0.0f};
    detail::LambdaRange thrust;
    detail::facet_interval<kRollPitch, kThrustOnly, false, false, true>(z, c.lower, c.upper, rt,
                                                                        b[0], b[1], thrust);
    detail::facet_interval<kRollPitch | kYawOnly, kThrustOnly, true, false, true>(
        z, c.lower, c.upper, rt, b[1], b[2], thrust);
    thrust.read(lo, hi);
    lo = lo > 0.0f ? lo : 0.0f;
    hi = hi < t_hi ? hi : t_hi;
    t = clamp_value(dt, lo, hi > lo ? hi : lo);
  }
  const float yaw_best[4] = {ar, ap, dy, t};
  if (!(attitude_all && t == dt) && mix_inside(c, yaw_best, u)) return FacetAnswer::Inside;
  // Level 4: s_yaw as high as the rest allows.
  float s_yaw = 1.0f;
  if (yaw_size > 0.0f) {
    const FacetRay r{{ar, ap, 0.0f, t}, {0.0f, 0.0f, dy, 0.0f}, yaw_size, 0.0f, 0.0f};
    constexpr unsigned kPoint = kRollPitch | kThrustOnly;
    detail::LambdaRange range;
    detail::facet_interval<kPoint, kYawOnly, false, false, false>(z, c.lower, c.upper, r, b[1],
                                                                  b[2], range);
    range.read(lo, hi);
    s_yaw = clamp_value(hi, s_yaw_lo, 1.0f);
  }
  a[0] = ar, a[1] = ap, a[2] = s_yaw * dy, a[3] = t;
  return mix_inside(c, a, u) ? FacetAnswer::Inside : FacetAnswer::TieBreak;
}

// The closed form's output into x (dim N) for a demand whose P d is outside the limits
// (prioritized_mix's first test): a* by facet_levels for the limits lo, hi, then the
// tie-break from P a*. False (x untouched) when the LP must answer: no closed form
// for this table or order, or the tie-break's budget or rounding stopped it.
template <int N, int M>
MIXER_NOINLINE bool facet_mix(const PrioritizedTables<N, M>& p,
               const MixerConfig& config, const float (&demand)[M], const float (&lo)[N],
               const float (&hi)[N], int left, float (&x)[N]) {
  const ZonotopeFacets<N>& z = p.facets;
  if (!z.ready || !p.right_inverse || !facet_order(config)) return false;
  int differ = 0;  // limits other than the cached ones (a failed rotor)
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  for (int i = 0; i < N; ++i) differ += (lo[i] != z.lo[i]) | (hi[i] != z.hi[i]);  // 4-wide
#else
  for (int i = 0; i < N && differ == 0; ++i) differ = (lo[i] != z.lo[i]) | (hi[i] != z.hi[i]);
#endif
  const bool cached = differ == 0;
  constexpr int K = ZonotopeFacets<N>::K;
  alignas(16) float own_lower[K], own_upper[K];  // for other limits (a failed rotor)
  FacetCycle<N, M> c{z, z.lower, z.upper, z.t0_lo, z.t0_hi, p.null_space.k == 0, lo, hi};
  if (!cached) {
    zonotope_cycle_bounds(z, lo, hi, own_lower, own_upper, c.lower, c.upper, c.t0_lo, c.t0_hi);
  }
  float a[4], u[N];
  const FacetAnswer answer = facet_levels(c, config, demand, a, u);
  if (answer == FacetAnswer::Lp) return false;
  const bool face = answer == FacetAnswer::TieBreak;
  if (answer != FacetAnswer::Inside && p.null_space.k > 0 &&
      !(face && facet_fiber(z, c.lower, c.upper, a, u, lo, hi, u)) &&
      !tiebreak_one_row(p.null_space, u, lo, hi, u)) {
    float target[N];
    for (int i = 0; i < N; ++i) target[i] = u[i];
    if (least_distance_tiebreak(p.null_space, target, lo, hi, u, left) == 0) return false;
  }
  detail::clamp_motors(u, lo, hi, x);
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
