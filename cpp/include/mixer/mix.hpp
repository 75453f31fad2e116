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
#include <cstring>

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

// The general cycle stays a call of its own: inlined into mix(), its register saves and
// stack frame would be paid by the common clip cycle too.
#if defined(__GNUC__) || defined(__clang__)
#define MIXER_NOINLINE __attribute__((noinline))
#else
#define MIXER_NOINLINE
#endif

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
    // One test per cycle for the register-only clip cycle (see mix()).
    plain_clip_ = config_.algorithm == Algorithm::Clip && !nonlinear_ && !slew_on_;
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
#if defined(__SSE2__)
    if constexpr (M == 4 && N % 4 == 0) {
      // The common cycle (clip, f = 0, no slew, no stopped motor, valid dt) with y kept in
      // registers from the clamp to the last store: the general path writes y to the stack
      // and reloads it for every step. Same operations in the same order per element. Any
      // other cycle goes to mix_general, out of line, so that this one saves no registers.
      if (plain_clip_ && is_finite(dt) && dt >= 0.0f && !any_stopped(state.stopped)) {
        alignas(16) float sanitized[M];
        alignas(16) float demand[M];
        const std::uint32_t flags =
            config_flags_ | sanitize_command(command, index_.lower, sanitized, demand);
        clip_cycle(state, sanitized, demand, result);
        result.flags = flags;
        return;
      }
    }
#endif
    mix_general(state, command, dt, result);
  }

 private:
  // Every cycle, with the portable loops (dt checked here: MIXER_ENSURE).
  MIXER_NOINLINE void mix_general(MixerState<N>& state, const float (&command)[M], float dt,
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

#if defined(__SSE2__)
  // mix() with clip, f = 0 (thrust = y), no slew and no stopped motor, for M == 4 and N a
  // multiple of 4: clip_mix, the state and output stores, motor_limit_codes and
  // allocation_feedback on SSE registers, each with the arithmetic of its portable loop.
  MIXER_INLINE void clip_cycle(MixerState<N>& state, const float (&sanitized)[M],
                               const float (&demand)[M], MixResult<N, M>& result) const {
    constexpr int kBlocks = N / 4;
    // At least one slot: an explicit instantiation compiles this for any N (never called
    // unless N % 4 == 0), and a zero-size array is ill-formed.
    constexpr int kSlots = kBlocks > 0 ? kBlocks : 1;
    const __m128 d = _mm_loadu_ps(demand);
    const __m128 d0 = _mm_shuffle_ps(d, d, 0x00);
    const __m128 d1 = _mm_shuffle_ps(d, d, 0x55);
    const __m128 d2 = _mm_shuffle_ps(d, d, 0xaa);
    const __m128 d3 = _mm_shuffle_ps(d, d, 0xff);
    __m128 y[kSlots];
    __m128i codes[kSlots];
    MIXER_UNROLL  // unrolled, y and the codes stay in registers (a loop spills them)
    for (int b = 0; b < kBlocks; ++b) {
      const int i = 4 * b;
      // clip_mix: the sum over the axes in table order, then max-then-min (maxps/minps are
      // exactly clamp_value's `a > b ? a : b` and `a < b ? a : b`, NaN -> lo included).
      __m128 sum = _mm_mul_ps(_mm_load_ps(mix_columns_[0] + i), d0);
      sum = _mm_add_ps(sum, _mm_mul_ps(_mm_load_ps(mix_columns_[1] + i), d1));
      sum = _mm_add_ps(sum, _mm_mul_ps(_mm_load_ps(mix_columns_[2] + i), d2));
      sum = _mm_add_ps(sum, _mm_mul_ps(_mm_load_ps(mix_columns_[3] + i), d3));
      const __m128 yb =
          _mm_min_ps(_mm_max_ps(sum, _mm_load_ps(limits_.lo + i)), _mm_load_ps(limits_.hi + i));
      y[b] = yb;
      _mm_storeu_ps(state.previous + i, yb);
      _mm_storeu_ps(result.outputs + i, yb);
      _mm_storeu_ps(result.thrust + i, yb);
      // motor_limit_codes (its SSE2 form): -1 at lo, +1 at hi (+1 when both).
      const __m128i upper = _mm_castps_si128(_mm_cmpge_ps(yb, _mm_load_ps(limits_.at_hi + i)));
      const __m128i lower = _mm_castps_si128(_mm_cmple_ps(yb, _mm_load_ps(limits_.at_lo + i)));
      codes[b] = _mm_sub_epi32(_mm_andnot_si128(upper, lower), upper);
    }
    state.initialised = true;
    int b = 0;
    MIXER_UNROLL
    for (; b + 2 <= kBlocks; b += 2) {
      const __m128i words = _mm_packs_epi32(codes[b], codes[b + 1]);
      _mm_storel_epi64(reinterpret_cast<__m128i*>(result.motor_limit + 4 * b),
                       _mm_packs_epi16(words, words));
    }
    if (b < kBlocks) {
      const __m128i words = _mm_packs_epi32(codes[b], codes[b]);
      const std::int32_t bytes = _mm_cvtsi128_si32(_mm_packs_epi16(words, words));
      std::memcpy(result.motor_limit + 4 * b, &bytes, sizeof bytes);
    }
    // allocation_feedback: effectiveness_times' even and odd partial sums in its order,
    // then the saturation codes as `above - below` from the compare masks.
    __m128 even = _mm_setzero_ps();
    __m128 odd = _mm_setzero_ps();
    MIXER_UNROLL
    for (int k = 0; k < kBlocks; ++k) {
      const int i = 4 * k;
      const __m128 t = y[k];
      const __m128 p0 = _mm_mul_ps(_mm_load_ps(effectiveness_columns_[i]), _mm_shuffle_ps(t, t, 0x00));
      const __m128 p1 =
          _mm_mul_ps(_mm_load_ps(effectiveness_columns_[i + 1]), _mm_shuffle_ps(t, t, 0x55));
      const __m128 p2 =
          _mm_mul_ps(_mm_load_ps(effectiveness_columns_[i + 2]), _mm_shuffle_ps(t, t, 0xaa));
      const __m128 p3 =
          _mm_mul_ps(_mm_load_ps(effectiveness_columns_[i + 3]), _mm_shuffle_ps(t, t, 0xff));
      even = _mm_add_ps(k == 0 ? p0 : _mm_add_ps(even, p0), p2);
      odd = _mm_add_ps(k == 0 ? p1 : _mm_add_ps(odd, p1), p3);
    }
    const __m128 achieved = _mm_add_ps(even, odd);
    _mm_storeu_ps(result.achieved, achieved);
    _mm_storeu_ps(result.unallocated, _mm_sub_ps(d, achieved));
    const __m128 s = _mm_loadu_ps(sanitized);
    const __m128 tol = _mm_set1_ps(kSaturationTolerance);
    const __m128i above =
        _mm_castps_si128(_mm_cmpgt_ps(s, _mm_add_ps(achieved, tol)));
    const __m128i below =
        _mm_castps_si128(_mm_cmplt_ps(s, _mm_sub_ps(achieved, tol)));
    const __m128i code = _mm_sub_epi32(below, above);  // masks are -1: above - below
    const __m128i words = _mm_packs_epi32(code, code);
    const std::int32_t bytes = _mm_cvtsi128_si32(_mm_packs_epi16(words, words));
    std::memcpy(result.saturation, &bytes, sizeof bytes);
  }
#endif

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
  bool plain_clip_ = false;  // clip, f = 0 and no slew: mix() may take clip_cycle()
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
