// One mixing cycle: command -> motor outputs and feedback (docs/mixer.md sections 2-5).
//
//   const mixer::Mixer<4, 4> quad(kQuadTables, config);  // once; tables must outlive it
//   mixer::MixerState<4> state;                           // the only mutable data
//   mixer::MixResult<4, 4> result;
//   quad.mix(state, command, dt, result);                 // every control cycle
//
// Mixer holds what is derived once from (tables, config): the axis lookup, the mix and
// effectiveness as column-major float arrays, the prepared px4 columns, the motor limits. The free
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
    CheckedTables<N, M> checked;
    tables_flags_ = check_tables(tables, checked) ? 0u : kFlagEnsureFailed;
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < M; ++j) {
        mix_columns_[j][i] = checked.mix(i, j);
        effectiveness_columns_[i][j] = checked.effectiveness(j, i);
      }
      output_min_[i] = checked.output_min[i];
      output_max_[i] = checked.output_max[i];
    }
    set_config(config);
  }

  // Validates and stores `config`; false if a field was clamped (MIXER_ENSURE). Every
  // result carries kFlagEnsureFailed while the config or the tables needed a fallback.
  // Everything that depends only on (tables, config) is derived here, not per cycle.
  bool set_config(const MixerConfig& config) {
    config_ = config;
    const bool valid = validate_config(config_);
    config_flags_ = tables_flags_ | (valid ? 0u : kFlagEnsureFailed);
    limits_ = make_motor_limits(output_min_, output_max_, config_.idle,
                                config_.thrust_model_factor);
    // f = 0: the thrust model is the identity, and both of its passes are skipped.
    nonlinear_ = config_.thrust_model_factor > 0.0f;
    slew_on_ = config_.slew_rate > 0.0f;
    const bool control_allocator = config_.algorithm == Algorithm::Px4Ca;
    const float min_entry = control_allocator ? kPx4CaMinEntry : kPx4MinEntry;
    for (int j = 0; j < M; ++j) {
      px4_columns_[j] = make_px4_column<N>(mix_columns_[j], output_min_, output_max_, min_entry,
                                           config_.yaw_headroom, control_allocator);
    }
    return valid;
  }

  const MixerConfig& config() const { return config_; }
  const MixerTables<N, M>& tables() const { return *tables_; }

  // command: dim M, command units, table axis order (any value, NaN and inf included);
  // dt: s since the previous cycle (slew limiting), finite and >= 0; state: updated.
  void mix(MixerState<N>& state, const float (&command)[M], float dt,
           MixResult<N, M>& result) const {
    alignas(16) float sanitized[M];
    alignas(16) float demand[M];
    std::uint32_t flags = config_flags_;
    flags |= sanitize_command(command, index_.lower, sanitized, demand);
    if (!MIXER_ENSURE(is_finite(dt) && dt >= 0.0f, "dt must be finite and >= 0 s")) {
      dt = 0.0f;
      flags |= kFlagEnsureFailed;
    }
    const bool stopped = any_stopped(state.stopped);
    // y's address is never passed to a call, so the compiler knows that nothing aliases it
    // and vectorizes the loops that write it (the rare stopped path returns by value).
    alignas(16) float y[N];
    if (stopped) {
      const Commands c = with_stopped(demand, state.stopped);
      for (int i = 0; i < N; ++i) {
        y[i] = c.y[i];
      }
    } else {
      commands(demand, limits_.lo, limits_.hi, y);
    }
    if (slew_on_ && state.initialised) {
      const float step = slew_step(config_.slew_rate, dt);
      if (step > 0.0f) {
        flags |= slew(step, state, stopped, y) ? kFlagSlewLimited : 0u;
      }
    }
    for (int i = 0; i < N; ++i) {
      state.previous[i] = y[i];
    }
    state.initialised = true;
    finish(y, state.stopped, stopped, sanitized, demand, result);
    result.flags = flags;
  }

 private:
  // Sections 3 and 4.1: the algorithm, the clip to [lo, hi] (normalized thrust), then the
  // motor commands y.
  MIXER_INLINE void commands(const float (&demand)[M], const float (&lo)[N],
                             const float (&hi)[N], float (&y)[N]) const {
    if (config_.algorithm == Algorithm::Clip) {
      clip_mix(mix_columns_, demand, lo, hi, y);
    } else {
      float by_axis[kMaxAxes] = {};
      Px4Columns<N> columns{};
      for (int a = 0; a < kMaxAxes; ++a) {
        const int j = index_.column[a];
        by_axis[a] = j < 0 ? 0.0f : demand[j];
        columns.column[a] = j < 0 ? nullptr : &px4_columns_[j];
      }
      px4_mix(columns, by_axis, config_.airmode, y);
      clamp_to_limits(y, lo, hi);
    }
    if (nonlinear_) {
      commands_from_thrust(y, limits_, config_.thrust_model_factor);
    }
  }

  // Motor commands returned by value (dim N), so that the caller's y never reaches a call.
  struct Commands {
    alignas(16) float y[N];
  };

  // The rare cycle with stopped motors: their limits are lo = hi = 0 (section 3) and
  // their commands exactly +0 (section 4.4).
  Commands with_stopped(const float (&demand)[M], const bool (&stopped)[N]) const {
    alignas(16) float lo[N];
    alignas(16) float hi[N];
    for (int i = 0; i < N; ++i) {
      lo[i] = stopped[i] ? 0.0f : limits_.lo[i];
      hi[i] = stopped[i] ? 0.0f : limits_.hi[i];
    }
    Commands c;
    commands(demand, lo, hi, c.y);
    stopped_to_zero(c.y, stopped);
    return c;
  }

  // Section 4.3, the rare cycle with slew limiting: y moved at most `step` from the previous
  // commands (stopped motors stay exactly 0); true if that changed some command.
  // Inlined: y's address must not reach a call (see mix()).
  MIXER_INLINE static bool slew(float step, const MixerState<N>& state, bool stopped,
                                float (&y)[N]) {
    alignas(16) float target[N];
    for (int i = 0; i < N; ++i) {
      target[i] = y[i];
    }
    slew_limit<N>(step, state.previous, target, y);
    if (stopped) {
      stopped_to_zero(y, state.stopped);
    }
    bool limited = false;
    for (int i = 0; i < N; ++i) {
      limited |= y[i] != target[i];
    }
    return limited;
  }

  // Section 5: everything the final commands y produce.
  MIXER_INLINE void finish(const float (&y)[N], const bool (&stopped)[N], bool any_stopped,
                           const float (&sanitized)[M], const float (&demand)[M],
                           MixResult<N, M>& result) const {
    // f = 0: the thrust is y itself (no copy).
    alignas(16) float curve[N];
    if (nonlinear_) {
      thrust_from_commands(y, config_.thrust_model_factor, curve);
    }
    const float(&thrust)[N] = nonlinear_ ? curve : y;
    for (int i = 0; i < N; ++i) {
      result.outputs[i] = y[i];
    }
    for (int i = 0; i < N; ++i) {
      result.thrust[i] = thrust[i];
    }
    motor_limit_codes(thrust, limits_, result.motor_limit);
    for (int i = 0; i < N && any_stopped; ++i) {
      result.motor_limit[i] = stopped[i] ? kMotorLimitStopped : result.motor_limit[i];
    }
    allocation_feedback(effectiveness_columns_, thrust, sanitized, demand, result.achieved,
                        result.unallocated, result.saturation);
  }

  // The tables' arithmetic data (checked copies, checked_tables.hpp), 16-byte aligned and laid
  // out for the loops: the mix by column (one contiguous N-vector per axis) and the
  // effectiveness by column (one contiguous M-vector per motor).
  alignas(16) float mix_columns_[M][N];
  alignas(16) float effectiveness_columns_[N][M];
  alignas(16) float output_min_[N];
  alignas(16) float output_max_[N];
  Px4Column<N> px4_columns_[M];  // the mix columns prepared for desaturation
  MotorLimits<N> limits_;
  const MixerTables<N, M>* tables_;
  AxisIndex<M> index_;
  MixerConfig config_;
  bool nonlinear_ = false;  // thrust_model_factor > 0
  bool slew_on_ = false;    // slew_rate > 0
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
