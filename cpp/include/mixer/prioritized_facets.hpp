// The prioritized allocator's closed form for flat tables (docs/prioritized.md section 3):
// the levels of the default order (attitude, [yaw reserve], thrust, yaw) as ray casts
// through the slabs of zonotope.hpp, no LP: each moves one variable along a ray from the
// point the earlier levels fixed, the later ones free over their segments. Then a* is
// known (the output: facet_mix.hpp).
#pragma once

#include "mixer/clip.hpp"
#include "mixer/facet_inside.hpp"
#include "mixer/facet_ray.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/prioritized_tables.hpp"
#include "mixer/tiebreak_one_row.hpp"
#include "mixer/zonotope_bounds.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// What the levels read: the slabs for this cycle's limits (SlabBounds, zonotope_bounds.hpp:
// read in place from the cache, or from facet_output_changed's frame) and the limits for the
// rest-at-best exit.
template <int N>
struct FacetCycle {
  const ZonotopeFacets<N>& z;
  SlabBounds bounds;
  float t0_lo, t0_hi;  // zonotope_t0's interval for these bounds
  bool square;         // E square (N = 4): no null space
  const float (&lo)[N];
  const float (&hi)[N];
};

enum class FacetAnswer { Lp, Inside, TieBreak, TieBreakInterior };

// The levels: a*, and u = P a* (Inside: within the limits, the answer; TieBreak: not;
// TieBreakInterior: not, and a* = d inside Z touching no slab, so facet_fiber has no face).
// Lp: no zero-torque output below T_hi's raise (the LP decides the flag). demand: dim M.
template <int N, int M>
MIXER_INLINE FacetAnswer facet_levels(const FacetCycle<N>& c, const MixerConfig& config,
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
      detail::in_zonotope<15u, false>(z, c.bounds, demand4, touching)) {
    for (int k = 0; k < 4; ++k) a[k] = demand4[k];
    if (detail::mix_inside<true>(c.z.mix, c.lo, c.hi, a, u)) return FacetAnswer::Inside;
    return touching ? FacetAnswer::TieBreak : FacetAnswer::TieBreakInterior;
  }
  const int* b = z.begin;  // the classes: with e_yaw, E alone, with e_thrust, with both
  float lo, hi;
  // Level 1: lambda = s_att, yaw over [0, d_yaw], thrust over [0, T_hi] free.
  float s_att = 1.0f;
  bool sure = att_size <= 0.0f;  // (d_att, 0, t_mid) surely in Z
  if (!sure) {
    const FacetRay r{{0.0f, 0.0f, 0.0f, 0.0f}, {dr, dp, 0.0f, 0.0f}, att_size, dy, t_hi};
    // s_att = 1 when d_att itself is in every slab (most saturating hex and octa demands give
    // up yaw or thrust, not attitude); else the ratios. First E's slabs: (d_att, yaw 0, a thrust
    // in [0, T_hi], mid-way between the zero-torque ones) surely in Z is d_att in every slab
    const float t_mid = 0.5f * (t0 + c.t0_hi), x[4] = {dr, dp, 0.0f, t_mid < t_hi ? t_mid : t_hi};
    sure = detail::in_zonotope<11u, true>(z, c.bounds, x, touching);
    s_att = sure ? 1.0f : detail::attitude_scale(z, c.bounds, r);
  }
  const float ar = s_att * dr, ap = s_att * dp;
  const float at_best[4] = {ar, ap, dy, clamp_value(dt, 0.0f, t_hi)};
  // a point that is d itself needs no mix: P d is outside (facet_mix's caller tested it)
  const bool attitude_all = z.mix_exact && ar == dr && ap == dp;
  if (!(attitude_all && at_best[3] == dt) &&
      detail::mix_inside<false>(c.z.mix, c.lo, c.hi, at_best, u)) {
    return FacetAnswer::Inside;
  }
  // Level 2, the yaw reserve: s_yaw up to min(1, R / |d_yaw|) with thrust free.
  float s_yaw_lo = 0.0f;
  if (config.yaw_reserve > 0.0f && yaw_size > 0.0f) {
    const FacetRay r{{ar, ap, 0.0f, 0.0f}, {0.0f, 0.0f, dy, 0.0f}, yaw_size, 0.0f, t_hi};
    detail::LambdaRange range;
    detail::facet_interval<kRollPitch, kYawOnly, false, true, false>(z, c.bounds, r, b[1],
                                                                      b[2], range);
    detail::facet_interval<kRollPitch, kYawOnly, false, false, false>(z, c.bounds, r,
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
  if (!(sure && detail::in_zonotope<15u, true>(z, c.bounds, x3, touching))) {
    const FacetRay rt{{ar, ap, y_res, 0.0f}, {0.0f, 0.0f, 0.0f, 1.0f}, 1.0f, dy - y_res, 0.0f};
    detail::LambdaRange thrust;
    detail::facet_interval<kRollPitch, kThrustOnly, false, false, true>(z, c.bounds, rt,
                                                                        b[0], b[1], thrust);
    detail::facet_interval<kRollPitch | kYawOnly, kThrustOnly, true, false, true>(
        z, c.bounds, rt, b[1], b[2], thrust);
    thrust.read(lo, hi);
    lo = lo > 0.0f ? lo : 0.0f;
    hi = hi < t_hi ? hi : t_hi;
    t = clamp_value(dt, lo, hi > lo ? hi : lo);
  }
  const float yaw_best[4] = {ar, ap, dy, t};
  if (!(attitude_all && t == dt) && detail::mix_inside<false>(c.z.mix, c.lo, c.hi, yaw_best, u)) {
    return FacetAnswer::Inside;
  }
  // Level 4: s_yaw as high as the rest allows.
  float s_yaw = 1.0f;
  if (yaw_size > 0.0f) {
    const FacetRay r{{ar, ap, 0.0f, t}, {0.0f, 0.0f, dy, 0.0f}, yaw_size, 0.0f, 0.0f};
    constexpr unsigned kPoint = kRollPitch | kThrustOnly;
    detail::LambdaRange range;
    detail::facet_interval<kPoint, kYawOnly, false, false, false>(z, c.bounds, r, b[1],
                                                                  b[2], range);
    range.read(lo, hi);
    s_yaw = clamp_value(hi, s_yaw_lo, 1.0f);
  }
  a[0] = ar, a[1] = ap, a[2] = s_yaw * dy, a[3] = t;
  return detail::mix_inside<true>(c.z.mix, c.lo, c.hi, a, u) ? FacetAnswer::Inside
                                                             : FacetAnswer::TieBreak;
}

MIXER_FP_STRICT_END
}  // namespace mixer
