// One mixing cycle: command -> motor outputs and feedback (docs/mixer.md sections 2-5).
//
//   const mixer::Mixer<4, 4> quad(kQuadTables, config);  // once; tables must outlive it
//   mixer::MixerState<4> state;                           // the only mutable data
//   mixer::MixResult<4, 4> result;
//   quad.mix(state, command, dt, result);                 // every control cycle
//
// Mixer holds what is derived once from (tables, config): the axis lookup, the mix and
// effectiveness as Eigen matrices, the prepared px4 columns, the motor limits. The free
// function mix() does the same in one call, rebuilding that data each time. No heap, no
// exceptions, loops bounded by N and M only.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "mixer/axis_index.hpp"
#include "mixer/checked_tables.hpp"
#include "mixer/clip.hpp"
#include "mixer/config.hpp"
#include "mixer/ensure.hpp"
#include "mixer/feedback.hpp"
#include "mixer/output_stage.hpp"
#include "mixer/px4_desaturate.hpp"
#include "mixer/result.hpp"
#include "mixer/sanitize.hpp"
#include "mixer/state.hpp"
#include "mixer/tables.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

namespace mixer {

template <int N, int M>
class Mixer {
 public:
  // tables: N rotors, M axes (docs/mixer.md section 1), checked and copied (checked_tables.hpp);
  // tables() returns the original, which must outlive the Mixer (generated tables are static).
  explicit Mixer(const MixerTables<N, M>& tables, const MixerConfig& config = MixerConfig{})
      : tables_(&tables), index_(make_axis_index(tables.axes)) {
    tables_flags_ = check_tables(tables, checked_) ? 0u : kFlagEnsureFailed;
    set_config(config);
  }

  // Validates and stores `config`; false if a field was clamped (MIXER_ENSURE). Every
  // result carries kFlagEnsureFailed while the config or the tables needed a fallback.
  bool set_config(const MixerConfig& config) {
    config_ = config;
    const bool valid = validate_config(config_);
    config_flags_ = tables_flags_ | (valid ? 0u : kFlagEnsureFailed);
    limits_ = make_motor_limits(checked_.output_min, checked_.output_max, config_.idle,
                                config_.thrust_model_factor);
    const bool control_allocator = config_.algorithm == Algorithm::Px4Ca;
    const float min_entry = control_allocator ? kPx4CaMinEntry : kPx4MinEntry;
    for (int j = 0; j < M; ++j) {
      px4_columns_[j] = make_px4_column<N>(checked_.mix.col(j).array(), min_entry);
    }
    px4_limits_.lo = as_vector(checked_.output_min);
    px4_limits_.hi = as_vector(checked_.output_max);
    px4_limits_.hi_yaw = px4_yaw_limit(px4_limits_.lo, px4_limits_.hi, config_.yaw_headroom,
                                       control_allocator);
    return valid;
  }

  const MixerConfig& config() const { return config_; }
  const MixerTables<N, M>& tables() const { return *tables_; }

  // command: dim M, command units, table axis order (any value, NaN and inf included);
  // dt: s since the previous cycle (slew limiting), finite and >= 0; state: updated.
  void mix(MixerState<N>& state, const float (&command)[M], float dt,
           MixResult<N, M>& result) const {
    float sanitized[M];
    float demand[M];
    std::uint32_t flags = config_flags_;
    flags |= sanitize_command(command, index_.lower, sanitized, demand);
    if (!MIXER_ENSURE(is_finite(dt) && dt >= 0.0f, "dt must be finite and >= 0 s")) {
      dt = 0.0f;
      flags |= kFlagEnsureFailed;
    }
    bool any_stopped = false;
    for (int i = 0; i < N; ++i) {
      any_stopped |= state.stopped[i];
    }
    MotorVector<N> y = any_stopped ? with_stopped(demand, state.stopped)
                                   : commands(demand, limits_.lo, limits_.hi);
    const float step = slew_step(config_.slew_rate, dt);
    if (step > 0.0f && state.initialised) {
      const MotorVector<N> target = y;
      y = slew_limit<N>(step, as_vector(state.previous), target);
      y = any_stopped ? stopped_to_zero(y, state.stopped) : y;  // stopped: 0, not slewed
      flags |= (y != target).any() ? kFlagSlewLimited : 0u;
    }
    as_vector(state.previous) = y;
    state.initialised = true;
    finish(y, state.stopped, any_stopped, sanitized, demand, result);
    result.flags = flags;
  }

 private:
  // Sections 3 and 4.1: the algorithm, the clip to [lo, hi] (normalized thrust), then the
  // motor commands y.
  MIXER_INLINE MotorVector<N> commands(const float (&demand)[M], const MotorVector<N>& lo,
                                       const MotorVector<N>& hi) const {
    const float f = config_.thrust_model_factor;
    if (config_.algorithm == Algorithm::Clip) {
      return commands_from_thrust(clip_mix(checked_.mix, demand, lo, hi), limits_, f);
    }
    float by_axis[kMaxAxes] = {};
    Px4Columns<N> columns{};
    for (int a = 0; a < kMaxAxes; ++a) {
      const int j = index_.column[a];
      by_axis[a] = j < 0 ? 0.0f : demand[j];
      columns.column[a] = j < 0 ? nullptr : &px4_columns_[j];
    }
    const MotorVector<N> x = px4_mix(columns, by_axis, config_.airmode, px4_limits_);
    return commands_from_thrust(clamp_to_limits(x, lo, hi), limits_, f);
  }

  // The rare cycle with stopped motors: their limits are lo = hi = 0 (section 3) and
  // their commands exactly +0 (section 4.4).
  MotorVector<N> with_stopped(const float (&demand)[M], const bool (&stopped)[N]) const {
    MotorVector<N> lo = limits_.lo;
    MotorVector<N> hi = limits_.hi;
    for (int i = 0; i < N; ++i) {
      lo(i) = stopped[i] ? 0.0f : lo(i);
      hi(i) = stopped[i] ? 0.0f : hi(i);
    }
    return stopped_to_zero(commands(demand, lo, hi), stopped);
  }

  // Section 5: everything the final commands y produce.
  MIXER_INLINE void finish(const MotorVector<N>& y, const bool (&stopped)[N], bool any_stopped,
                           const float (&sanitized)[M], const float (&demand)[M],
                           MixResult<N, M>& result) const {
    as_vector(result.outputs) = y;
    const MotorVector<N> thrust = thrust_from_commands(y, config_.thrust_model_factor);
    as_vector(result.thrust) = thrust;
    motor_limit_codes(thrust, limits_, result.motor_limit);
    for (int i = 0; i < N && any_stopped; ++i) {
      result.motor_limit[i] = stopped[i] ? kMotorLimitStopped : result.motor_limit[i];
    }
    allocation_feedback(checked_.effectiveness, thrust, sanitized, demand, result.achieved,
                        result.unallocated, result.saturation);
  }

  const MixerTables<N, M>* tables_;
  AxisIndex<M> index_;
  CheckedTables<N, M> checked_;
  Px4Column<N> px4_columns_[M];  // the mix columns prepared for desaturation
  Px4Limits<N> px4_limits_;
  MotorLimits<N> limits_;
  MixerConfig config_;
  std::uint32_t tables_flags_ = 0u;
  std::uint32_t config_flags_ = 0u;
};

// One cycle in one call: builds the Mixer for (tables, config), then mixes (see above).
template <int N, int M>
void mix(const MixerTables<N, M>& tables, const MixerConfig& config, MixerState<N>& state,
         const float (&command)[M], float dt, MixResult<N, M>& result) {
  const Mixer<N, M> mixer(tables, config);
  mixer.mix(state, command, dt, result);
}

}  // namespace mixer
