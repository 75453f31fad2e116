// One mixing cycle: command -> motor outputs and feedback (docs/mixer.md sections 2-5).
//
//   constexpr mixer::Mixer<4, 4> quad(kQuadTables, config);  // in flash: tables static
//   mixer::MixerState<4> state;                               // the only mutable data, and
//   quad.mix(state, command, dt, result);                     // every cycle (a MixResult)
// Mixer holds what is derived once from (tables, config) (prepared_tables.hpp), built by a
// constexpr constructor for every algorithm, the prioritized one included (a constexpr
// Mixer is data in flash and its set-up code is not linked; a table or config that fails
// its check then fails to compile, at the MIXER_ENSURE), and runs the cycle on it
// (cycle.hpp; on a Cortex-M unrolled, with section 5 in one pass: finish_scalar.hpp)
// or the register-only clip cycle that equals it bit for bit (clip_cycle_sse2.hpp where
// SSE2 allows, clip_cycle_scalar.hpp without SIMD, clip_cycle_m4.hpp on a Cortex-M4F for
// 4 or 8 rotors). Mixer<N, M> links every algorithm;
// Mixer<N, M, Algorithm::Clip> only the listed ones (linked.hpp). The free function mix()
// does the same in one call, rebuilding that data each time. No heap, no exceptions, loops
// bounded by N and M.
#pragma once

#include <cstdint>

#include "mixer/clip_cycle_m4.hpp"
#include "mixer/clip_cycle_scalar.hpp"
#include "mixer/clip_cycle_sse2.hpp"
#include "mixer/config.hpp"
#include "mixer/cycle.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/linked.hpp"
#include "mixer/output_stage.hpp"
#include "mixer/prepared_tables.hpp"
#include "mixer/result.hpp"
#include "mixer/sanitize.hpp"
#include "mixer/state.hpp"
#include "mixer/tables.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

template <int N, int M, Algorithm... kLinked>
class Mixer {
  using L = Linked<kLinked...>;

 public:
  // tables: N rotors, M axes (docs/mixer.md section 1), checked and copied (checked_tables.hpp);
  // tables() returns the original, which must outlive the Mixer (generated tables are static).
  constexpr explicit Mixer(const MixerTables<N, M>& tables,
                           const MixerConfig& config = L::default_config())
      : prepared_{}, tables_(&tables) {
    prepare_tables(tables, prepared_);
    set_config(config);
  }

  // Validates and stores `config`; false if a field was clamped (MIXER_ENSURE). Everything
  // that depends only on (tables, config) is derived here, not per cycle (prepare_config).
  constexpr bool set_config(const MixerConfig& config) {
    return prepare_config<L>(config, prepared_);
  }

  constexpr const MixerConfig& config() const { return prepared_.config; }
  constexpr const MixerTables<N, M>& tables() const { return *tables_; }
  // What was derived from (tables, config), read-only: to check that a Mixer built at
  // compile time holds what one built at run time does (cpp/tests/constexpr_mixer.cpp).
  constexpr const PreparedTables<N, M, L::kPrioritized>& prepared() const { return prepared_; }

  // command: dim M, command units, table axis order (any value, NaN and inf included);
  // dt: s since the previous cycle (slew limiting), finite and >= 0; state: updated.
  void mix(MixerState<N>& state, const float (&command)[M], float dt,
           MixResult<N, M>& result) const {
    // MIXER_PORTABLE_ONLY: no fast path (tests/test_cpp_fast_paths.py compares them with it).
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
    if constexpr (M == 4 && L::has(Algorithm::Clip)) {
      // The common cycle (clip, f = 0, no slew, no stopped motor, valid dt, a finite
      // command) with y kept in registers (clip_cycle_sse2.hpp), for every rotor count
      // (padding.hpp). Any other cycle goes to mix_general, out of line, so that this one
      // saves no registers.
      if (prepared_.plain_clip && valid_step_sse2(dt) && !any_stopped(state.stopped) &&
          finite_command(command)) {
        if constexpr (kPadding<N>) {  // N % 4 != 0: with inert padding motors (padding.hpp)
          clip_cycle_sse2<N>(prepared_.padded.mix_columns, prepared_.padded.effectiveness_columns,
                             prepared_.padded.limits, command, prepared_.index.lower,
                             prepared_.config_flags, state, result);
        } else {
          clip_cycle_sse2(prepared_.mix_columns, prepared_.effectiveness_columns,
                          prepared_.limits, command, prepared_.index.lower,
                          prepared_.config_flags, state, result);
        }
        return;
      }
    }
#elif !defined(MIXER_PORTABLE_ONLY)
#if defined(MIXER_CLIP_M4)
    if constexpr (L::has(Algorithm::Clip) && kClipM4<N, M>) {
      // A Cortex-M4F, four axes, 4 or 8 rotors: the common clip cycle, stopped motors
      // included, in Thumb-2 (clip_cycle_m4.hpp); any other cycle sanitizes in mix_general.
      if (prepared_.clip_m4.on && valid_step(dt)) {
        clip_cycle_m4(prepared_.clip_m4.words, command, state, result);  // result.flags too
        return;
      }
    } else  // (else if constexpr: the other Cortex-M clip cycle below)
#endif
    if constexpr (L::has(Algorithm::Clip)) {
      // No SIMD (a Cortex-M): the common clip cycle, stopped motors included, in one pass
      // kept in registers (clip_cycle_scalar.hpp); any other goes to mix_rare, given the
      // command sanitized here (one copy of sanitize_command in flash), kept in the result
      // until section 5 (CycleArray, result.hpp): neither frame holds it.
      CycleArray<M, true> sanitized(result.achieved), demand(result.unallocated);
      const std::uint32_t flags = prepared_.config_flags |
          sanitize_command(command, prepared_.index.lower, sanitized.values, demand.values);
      if (prepared_.plain_clip && is_finite(dt) && dt >= 0.0f) {
        clip_cycle_scalar(prepared_.mix_columns, prepared_.effectiveness_columns,
                          prepared_.clip_bounds, sanitized.values, demand.values, state, result);
        result.flags = flags;
        return;
      }
      mix_rare(state, flags, dt, result);
      return;
    } else {
      // No fast path (the Mixer links no clip): the cycle itself, here. (A call to
      // mix_general would add a frame and three instructions: GCC for Arm EABI makes no
      // tail call to a template instance, a weak symbol.)
      mix_cycle<L>(prepared_, state, command, dt, result);
      return;
    }
#endif
    mix_general(state, command, dt, result);
  }

 private:
  // Every cycle, with the portable loops (cycle.hpp). Out of line (MIXER_NOINLINE): inlined
  // into mix(), its register saves and stack frame would be paid by the register-only clip
  // cycle too.
  MIXER_NOINLINE void mix_general(MixerState<N>& state, const float (&command)[M], float dt,
                                  MixResult<N, M>& result) const {
    mix_cycle<L>(prepared_, state, command, dt, result);
  }

  // mix_general from the command sanitized into result's achieved and unallocated (the
  // Cortex-M clip cycle's rare ones), out of line.
  MIXER_NOINLINE void mix_rare(MixerState<N>& state, std::uint32_t flags, float dt,
                               MixResult<N, M>& result) const {
    mix_sanitized<L>(prepared_, state, result.achieved, result.unallocated, flags, dt, result);
  }

  PreparedTables<N, M, L::kPrioritized> prepared_;  // everything derived from (tables, config)
  const MixerTables<N, M>* tables_;
};

// One cycle in one call: builds the Mixer for (tables, config), then mixes (see above).
template <int N, int M>
void mix(const MixerTables<N, M>& tables, const MixerConfig& config, MixerState<N>& state,
         const float (&command)[M], float dt, MixResult<N, M>& result) {
  const Mixer<N, M> mixer(tables, config);
  mixer.mix(state, command, dt, result);
}
MIXER_FP_STRICT_END
}  // namespace mixer
