// What a Mixer derives once from (tables, config) and reads every cycle (docs/mixer.md
// sections 1, 3 and 4): the checked tables laid out for the loops, the axis lookup, the px4
// columns, the motor limits, and the switches that pick a cycle's path. Built at start-up
// or at compile time (constexpr) and on set_config(), never per cycle; the mutable data of
// a cycle is MixerState (state.hpp).
#pragma once

#include <cstdint>
#include <type_traits>

#include "mixer/axis_index.hpp"
#include "mixer/linked.hpp"
#include "mixer/checked_tables.hpp"
#include "mixer/clip_cycle_m4.hpp"
#include "mixer/config.hpp"
#include "mixer/finish_scalar.hpp"
#include "mixer/ensure.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/output_stage.hpp"
#include "mixer/padding.hpp"
#include "mixer/prioritized_tables.hpp"
#include "mixer/px4_column.hpp"
#include "mixer/tables.hpp"
#include "mixer/types.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// Stands in for PrioritizedTables in a Mixer that does not link the prioritized allocator.
struct NoPrioritizedTables {};

// kPrioritized: holds the prioritized allocator's tables (only a Mixer linking it does).
// Every member has an initializer, so that a Mixer can be a constexpr object (mix.hpp).
template <int N, int M, bool kPrioritized = true>
struct PreparedTables {
  // The tables' arithmetic data (checked copies, checked_tables.hpp), 16-byte aligned and
  // laid out for the loops: the mix by column (one contiguous N-vector per axis) and the
  // effectiveness by column (one contiguous M-vector per motor). What every cycle reads
  // comes first and together (a few cache lines; the cold set-up data follows it): spread
  // over the 2 KB of this struct, the clip cycle's loads could alias the caller's stores
  // to MixResult (4K aliasing) and ran at a third of their speed in bench/bench_mixer.py.
  alignas(16) float mix_columns[M][N] = {};
  alignas(16) float effectiveness_columns[N][M] = {};
  MotorLimits<N> limits{};
  AxisIndex<M> index{};
  std::uint32_t tables_flags = 0u;
  std::uint32_t config_flags = 0u;
  bool nonlinear = false;   // thrust_model_factor > 0
  bool slew_on = false;     // slew_rate > 0
  bool plain_clip = false;  // clip, f = 0 and no slew: Mixer::mix() may take a clip cycle
  std::conditional_t<kPadding<N>, Padding<N, M>, NoPadding> padded{};  // padding.hpp
  MixerConfig config{};
  Px4Column<N> px4_columns[M] = {};  // the mix columns prepared for desaturation
  Px4Plan px4_plan{};                // their steps for config.airmode (px4_scalar.hpp)
  Px4Window px4_limits{};            // limits.lo, .hi as one bit window (px4_scalar.hpp)
  alignas(16) float clip_bounds[N][kClipBounds] = {};  // lo, hi, at_lo, at_hi: finish_scalar
  ClipWordsFor<N, M> clip_m4{};  // the Cortex-M4F clip cycle's data (clip_cycle_m4.hpp)
  alignas(16) float output_min[N] = {};
  alignas(16) float output_max[N] = {};
  Axis axes[M] = {};
  bool prioritized_ready = false;
  // groups, LP rows, null space (prioritized.hpp): built by the first prepare_config() that
  // selects the prioritized allocator (constexpr too: at compile time for a constexpr Mixer).
  std::conditional_t<kPrioritized, PrioritizedTables<N, M>, NoPrioritizedTables> prioritized{};
};

// The table part: checks `tables` (checked_tables.hpp) and copies them into `prepared` by
// column. Call prepare_config() next: the limits and px4 columns depend on the config too.
template <int N, int M, bool kPrioritized>
constexpr void prepare_tables(const MixerTables<N, M>& tables,
                              PreparedTables<N, M, kPrioritized>& prepared) {
  prepared.index = make_axis_index(tables.axes);
  CheckedTables<N, M> checked{};
  prepared.tables_flags = check_tables(tables, checked) ? 0u : kFlagEnsureFailed;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < M; ++j) {
      prepared.mix_columns[j][i] = checked.mix[i][j];
      prepared.effectiveness_columns[i][j] = checked.effectiveness[j][i];
    }
    prepared.output_min[i] = checked.output_min[i];
    prepared.output_max[i] = checked.output_max[i];
  }
  for (int j = 0; j < M; ++j) {
    prepared.axes[j] = tables.axes[j];
  }
}

// The config part: validates and stores `config`; false if a field was clamped
// (MIXER_ENSURE). Every result carries kFlagEnsureFailed while the config or the tables
// needed a fallback (config_flags). L (linked.hpp): the algorithms the Mixer links; a config
// naming another one gets L's fallback.
template <typename L, int N, int M, bool kPrioritized>
constexpr bool prepare_config(const MixerConfig& config,
                              PreparedTables<N, M, kPrioritized>& prepared) {
  prepared.config = config;
  bool valid = validate_config(prepared.config);
  if (!MIXER_ENSURE(L::has(prepared.config.algorithm), "algorithm must be one the Mixer links")) {
    prepared.config.algorithm = L::fallback();
    valid = false;
  }
  if constexpr (kPrioritized) {
    if (prepared.config.algorithm == Algorithm::Prioritized && !prepared.prioritized_ready) {
      make_prioritized_tables(prepared.effectiveness_columns, prepared.mix_columns,
                              prepared.axes, prepared.prioritized);
      prepared.prioritized_ready = true;
    }
  }
  prepared.config_flags = prepared.tables_flags | (valid ? 0u : kFlagEnsureFailed);
  prepared.limits = make_motor_limits(prepared.output_min, prepared.output_max,
                                      prepared.config.idle, prepared.config.thrust_model_factor);
  if constexpr (kPrioritized) {
    if (prepared.prioritized_ready) {
      set_prioritized_limits(prepared.prioritized, prepared.mix_columns,
                             prepared.effectiveness_columns, prepared.limits.lo,
                             prepared.limits.hi);
    }
  }
  for (int i = 0; i < N; ++i) {
    prepared.clip_bounds[i][0] = prepared.limits.lo[i];
    prepared.clip_bounds[i][1] = prepared.limits.hi[i];
    prepared.clip_bounds[i][2] = prepared.limits.at_lo[i];
    prepared.clip_bounds[i][3] = prepared.limits.at_hi[i];
  }
  // f = 0: the thrust model is the identity, and both of its passes are skipped.
  prepared.nonlinear = prepared.config.thrust_model_factor > 0.0f;
  prepared.slew_on = prepared.config.slew_rate > 0.0f;
  // One test per cycle for the register-only clip cycle (Mixer::mix()).
  prepared.plain_clip =
      prepared.config.algorithm == Algorithm::Clip && !prepared.nonlinear && !prepared.slew_on;
  if constexpr (!std::is_same_v<ClipWordsFor<N, M>, NoClipWords>) {
    prepared.clip_m4.on = prepare_clip_words(prepared.mix_columns, prepared.effectiveness_columns,
                                             prepared.limits, prepared.index.lower,
                                             prepared.config_flags, prepared.clip_m4.words) &&
                          prepared.plain_clip;
  }
  const bool control_allocator = prepared.config.algorithm == Algorithm::Px4Ca;
  const float min_entry = control_allocator ? kPx4CaMinEntry : kPx4MinEntry;
  for (int j = 0; j < M && L::kPx4; ++j) {
    prepared.px4_columns[j] =
        make_px4_column<N>(prepared.mix_columns[j], prepared.output_min, prepared.output_max,
                           min_entry, prepared.config.yaw_headroom, control_allocator);
  }
  prepared.px4_plan = make_px4_plan(prepared.index, prepared.config.airmode);
  prepared.px4_limits = Px4Window{0u, 0xffffffffu};
  for (int i = 0; i < N && L::kPx4; ++i) {
    prepared.px4_limits = intersect(
        prepared.px4_limits, make_px4_window(prepared.limits.lo[i], prepared.limits.hi[i]));
  }
  if constexpr (kPadding<N>) {
    fill_padding(prepared.mix_columns, prepared.effectiveness_columns, prepared.limits,
                 prepared.px4_columns, prepared.padded);
  }
  return valid;
}

MIXER_FP_STRICT_END
}  // namespace mixer
