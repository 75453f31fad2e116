// The steps of one mixing cycle on the prepared data (docs/mixer.md sections 2-5), as free
// functions of PreparedTables: Mixer::mix() (mix.hpp) runs them. L (linked.hpp) is the set
// of algorithms the Mixer links: the others are not compiled, and a Mixer that links one
// algorithm never tests config.algorithm. Portable loops over the motors (vectorized by GCC
// on x86, plain scalar code on a Cortex-M); no heap, loops bounded by N and M.
#pragma once

#include <cstdint>

#include "mixer/clip.hpp"
#include "mixer/clip_cycle_scalar.hpp"
#include "mixer/config.hpp"
#include "mixer/ensure.hpp"
#include "mixer/feedback.hpp"
#include "mixer/cycle_m4.hpp"
#include "mixer/finish_scalar.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/linked.hpp"
#include "mixer/output_stage.hpp"
#include "mixer/padding.hpp"
#include "mixer/prepared_tables.hpp"
#include "mixer/prioritized.hpp"
#include "mixer/px4_column.hpp"
#include "mixer/px4_desaturate.hpp"
#include "mixer/px4_scalar.hpp"
#include "mixer/result.hpp"
#include "mixer/sanitize.hpp"
#include "mixer/state.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// True if this cycle runs algorithm `a`: always, if it is the only one linked.
template <typename L>
constexpr bool runs(const MixerConfig& config, Algorithm a) {
  return L::only(a) || (L::has(a) && config.algorithm == a);
}

// px4 and px4-ca (section 3): columns: the prepared mix columns (table order, dim K: N or
// N with padding motors), demand: dim M, table order. x: dim K, before the final clip.
template <int K, int M>
MIXER_INLINE void px4_outputs(const Px4Column<K> (&columns)[M], const AxisIndex<M>& index,
                              Airmode airmode, const float (&demand)[M], float (&x)[K]) {
  px4_mix(columns, index, airmode, demand, x);
}

// Section 3: the algorithm's outputs x in [lo, hi] (normalized thrust), into y (dim N);
// returns the algorithm's flags (prioritized: docs/prioritized.md).
template <typename L, int N, int M, bool P>
MIXER_INLINE std::uint32_t algorithm_outputs(const PreparedTables<N, M, P>& p,
                                             const float (&demand)[M], const float (&lo)[N],
                                             const float (&hi)[N], float (&y)[N]) {
  if constexpr (L::has(Algorithm::Clip)) {
    if (runs<L>(p.config, Algorithm::Clip)) {
      clip_mix(p.mix_columns, demand, lo, hi, y);
      return 0u;
    }
  }
  if constexpr (L::kPrioritized && P) {
    if (runs<L>(p.config, Algorithm::Prioritized)) {
      const PrioritizedOutput<N> o = prioritized_mix(p.mix_columns, p.effectiveness_columns,
                                                     p.prioritized, p.config, demand, lo, hi);
      for (int i = 0; i < N; ++i) y[i] = o.x[i];
      return o.flags;
    }
  }
  if constexpr (L::kPx4) {
#if !defined(__SSE2__)
    px4_mix_scalar(p.px4_columns, p.px4_plan, demand, p.px4_limits, lo, hi, y);  // no SIMD
    return 0u;
#else
    if constexpr (kPadding<N>) {  // with inert padding motors, 4-wide (padding.hpp)
      alignas(16) float x[Padding<N, M>::P];
      px4_outputs(p.padded.px4_columns, p.index, p.config.airmode, demand, x);
      clamp_to_limits(x, p.padded.limits.lo, p.padded.limits.hi);  // 4-wide: no scalar tail
      for (int i = 0; i < N; ++i) y[i] = x[i];
      return 0u;
    } else {
      px4_outputs(p.px4_columns, p.index, p.config.airmode, demand, y);
    }
#endif
    clamp_to_limits(y, lo, hi);
  }
  return 0u;
}

// Section 5: everything the final commands y produce (thrust, feedback, limit codes).
// kRare: the cycle is a rare one (the Mixer has a fast path for its common cycle).
template <bool kRare, int N, int M, bool P>
MIXER_INLINE void finish_cycle(const PreparedTables<N, M, P>& p, const float (&y)[N],
                               MixerState<N>& state, bool any_stopped,
                               const float (&sanitized)[M], const float (&demand)[M],
                               MixResult<N, M>& result) {
  // f = 0: the thrust is y itself (no copy); else t(y), without SIMD in result.thrust.
  CycleArray<N, kNoSimd> curve(result.thrust);
  if (p.nonlinear) {
    thrust_from_commands(y, p.config.thrust_model_factor, curve.values);
  }
  const float(&thrust)[N] = p.nonlinear ? curve.values : y;
#if !defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  // No SIMD (a Cortex-M): the same in one unrolled pass (finish_scalar.hpp), or in a
  // rolled one for a rare cycle (clip_cycle_scalar.hpp: less flash).
  if constexpr (kRare) {
    finish_rolled(p.effectiveness_columns, p.clip_bounds, y, thrust, state.stopped, sanitized,
                  demand, result);
    return;
  } else {
#if defined(MIXER_FINISH_M4)
    if constexpr (kFinishM4<N, M>) {  // a Cortex-M4F: the same in Thumb-2 (finish_m4.hpp)
      return finish_m4(p.effectiveness_columns, p.clip_bounds, y, state.previous, thrust,
                       state.stopped, sanitized, demand, result);
    }
#endif
    finish_scalar(p.effectiveness_columns, p.clip_bounds, y, thrust, sanitized, demand, result);
    for (int i = 0; i < N && any_stopped; ++i) {
      result.motor_limit[i] = state.stopped[i] ? kMotorLimitStopped : result.motor_limit[i];
    }
    return;
  }
#endif
  for (int i = 0; i < N; ++i) {
    result.outputs[i] = y[i];
  }
  for (int i = 0; i < N; ++i) {
    result.thrust[i] = thrust[i];
  }
  motor_limit_codes(thrust, p.limits, result.motor_limit);
  for (int i = 0; i < N && any_stopped; ++i) {
    result.motor_limit[i] = state.stopped[i] ? kMotorLimitStopped : result.motor_limit[i];
  }
  allocation_feedback(p.effectiveness_columns, thrust, sanitized, demand, result.achieved,
                      result.unallocated, result.saturation);
}

// Every cycle, with the portable loops (dt checked here: MIXER_ENSURE). Stopped motors
// (section 4.4) run through the same algorithm code with their limits lo = hi = 0.
// mix_sanitized: from the sanitized command and demand (dim M) and the flags so far.
template <typename L, int N, int M, bool P>
MIXER_INLINE void mix_sanitized(const PreparedTables<N, M, P>& p, MixerState<N>& state,
                                const float (&sanitized)[M], const float (&demand)[M],
                                std::uint32_t flags, float dt, MixResult<N, M>& result) {
  if (!MIXER_ENSURE(is_finite(dt) && dt >= 0.0f, "dt must be finite and >= 0 s")) {
    dt = 0.0f;
    flags |= kFlagEnsureFailed;
  }
  const bool stopped = any_stopped(state.stopped);
  // A stopped motor's limits are lo = hi = 0 (section 4.4). Only the prioritized allocator
  // needs them as such (they are constraints of its LP); clip and px4 give the same outputs
  // from the running limits, as stopped_to_zero below sets the motor's command to +0.
  alignas(kLocalAlign) float stopped_lo[L::kPrioritized ? N : 1];
  alignas(kLocalAlign) float stopped_hi[L::kPrioritized ? N : 1];
  bool stopped_limits = false;
  if constexpr (L::kPrioritized) {
    stopped_limits = stopped && runs<L>(p.config, Algorithm::Prioritized);
    for (int i = 0; i < N && stopped_limits; ++i) {
      stopped_lo[i] = state.stopped[i] ? 0.0f : p.limits.lo[i];
      stopped_hi[i] = state.stopped[i] ? 0.0f : p.limits.hi[i];
    }
  }
  const float(&lo)[N] = *(stopped_limits ? reinterpret_cast<const float(*)[N]>(&stopped_lo)
                                         : &p.limits.lo);
  const float(&hi)[N] = *(stopped_limits ? reinterpret_cast<const float(*)[N]>(&stopped_hi)
                                         : &p.limits.hi);
  // y's address is never passed to a call, so the compiler knows that nothing aliases it
  // and vectorizes the loops that write it.
  alignas(kLocalAlign) float y[N];
  flags |= algorithm_outputs<L>(p, demand, lo, hi, y);
  if (p.nonlinear) {
    commands_from_thrust(y, p.limits, p.config.thrust_model_factor);
  }
  if (stopped) {
    stopped_to_zero_general<L::only(Algorithm::Clip)>(y, state.stopped);
  }
  if (p.slew_on && state.initialised) {
    const float step = slew_step(p.config.slew_rate, dt);
    if (step > 0.0f) {
      CycleArray<N, kNoSimd> target(result.outputs);  // the commands before the limit
      flags |= slew_commands(step, state, stopped, y, target.values) ? kFlagSlewLimited : 0u;
    }
  }
  MIXER_UNROLL_SCALAR  // (or finish_m4 copies y: kFinishM4Previous)
  for (int i = 0; i < N && !kFinishM4Previous<L, N, M>; ++i) state.previous[i] = y[i];
  state.initialised = true;
  finish_cycle<L::only(Algorithm::Clip)>(p, y, state, stopped, sanitized, demand, result);
  result.flags = flags;
}

template <typename L, int N, int M, bool P>
MIXER_INLINE void mix_cycle(const PreparedTables<N, M, P>& p, MixerState<N>& state,
                            const float (&command)[M], float dt, MixResult<N, M>& result) {
  CycleArray<M, kKeepInResult<M>> sanitized(result.achieved), demand(result.unallocated);
  const std::uint32_t flags = p.config_flags | sanitize_general<L::only(Algorithm::Clip)>(
      command, p.index.lower, sanitized.values, demand.values);
  mix_sanitized<L>(p, state, sanitized.values, demand.values, flags, dt, result);
}

MIXER_FP_STRICT_END
}  // namespace mixer
