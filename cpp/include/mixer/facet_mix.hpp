// The prioritized allocator's closed form for flat tables, whole (docs/prioritized.md
// section 3): the levels (prioritized_facets.hpp) for this cycle's slab bounds, then the
// output: P a* where it is inside the limits, else the tie-break on the face a* touched
// (facet_fiber.hpp), by one guessed active row (tiebreak_one_row.hpp) or in general
// (least_distance.hpp), from u0 = P a* (E P = I).
#pragma once

#include "mixer/clip.hpp"
#include "mixer/facet_fiber.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/least_distance.hpp"
#include "mixer/prioritized_facets.hpp"
#include "mixer/prioritized_tables.hpp"
#include "mixer/tiebreak_one_row.hpp"
#include "mixer/zonotope_bounds.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// facet_levels, then the tie-break in closed form where it applies: Inside, u is the output;
// TieBreak, u = P a* for least_distance_tiebreak; Lp. bounds, t0_lo, t0_hi: the slabs and
// T_0's interval for the limits lo, hi. Out of line on a Cortex-M: none of its frame is on
// the stack while least_distance_tiebreak runs (inlined where SSE2 is: there the call cost
// more).
template <int N, int M>
MIXER_INLINE_SIMD FacetAnswer facet_output(const PrioritizedTables<N, M>& p,
                                           const MixerConfig& config, const float (&demand)[M],
                                           const float (&lo)[N], const float (&hi)[N],
                                           SlabBounds bounds, float t0_lo, float t0_hi,
                                           float (&u)[N]) {
  const ZonotopeFacets<N>& z = p.facets;
  const bool square = p.null_space.k == 0;
  const FacetCycle<N> c{z, bounds, t0_lo, t0_hi, square, lo, hi};
  float a[4];
  const FacetAnswer answer = facet_levels(c, config, demand, a, u);
  if (answer == FacetAnswer::Lp || answer == FacetAnswer::Inside || square) {
    return answer == FacetAnswer::Lp ? FacetAnswer::Lp : FacetAnswer::Inside;
  }
  if ((answer == FacetAnswer::TieBreak && facet_fiber(z, bounds, a, u, lo, hi, u)) ||
      tiebreak_one_row(p.null_space, u, lo, hi, u)) {
    return FacetAnswer::Inside;
  }
  return FacetAnswer::TieBreak;
}

// facet_output for limits the cache does not hold (two motors stopped or more: rare): their
// bounds computed into this frame first (2 K floats), in its own function so that the
// common cycle's frame holds none of them, and one facet_output in flash serves both.
template <int N, int M>
MIXER_NOINLINE FacetAnswer facet_output_changed(const PrioritizedTables<N, M>& p,
                                                const MixerConfig& config,
                                                const float (&demand)[M], const float (&lo)[N],
                                                const float (&hi)[N], float (&u)[N]) {
  const ZonotopeFacets<N>& z = p.facets;
  alignas(16) float lower[ZonotopeFacets<N>::K], upper[ZonotopeFacets<N>::K];
  int motor = -1;
  zonotope_bounds_changed(z, lo, hi, lower, upper, motor);
  const SlabBounds bounds{lower, upper};
  float t0_lo = 0.0f, t0_hi = 0.0f;
  zonotope_t0(z, bounds, t0_lo, t0_hi);
  return facet_output(p, config, demand, lo, hi, bounds, t0_lo, t0_hi, u);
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
  const int which = cached_bounds(z, lo, hi);
  float u[N];
  const bool own = which == -1;
  const FacetAnswer answer =
      which == -2 ? facet_output_changed(p, config, demand, lo, hi, u)
                  : facet_output(p, config, demand, lo, hi,
                                 SlabBounds{own ? z.lower : z.stopped_lower[which],
                                            own ? z.upper : z.stopped_upper[which]},
                                 own ? z.t0_lo : z.t0_stopped[which][0],
                                 own ? z.t0_hi : z.t0_stopped[which][1], u);
  if (answer == FacetAnswer::Lp) return false;
  // u = P a* is the target as well: least_distance_tiebreak reads target before writing u
  if (answer == FacetAnswer::TieBreak &&
      least_distance_tiebreak(p.null_space, u, lo, hi, u, left) == 0) {
    return false;
  }
  detail::clamp_motors(u, lo, hi, x);
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
