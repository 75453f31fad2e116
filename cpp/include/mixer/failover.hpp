// Failure tables for the PX4-compatible algorithms (docs/mixer.md section 6): a Mixer for the
// healthy tables and one per single rotor failure (`mixer-py generate --failure-tables`:
// failure_tables[i] is the pseudo-inverse of the other rotors' effectiveness, healthy scales
// kept, row i zero). Each cycle mixes with the table the state's stopped mask selects:
//
//   const mixer::FailoverMixer<6, 4> hexa(kHexaTables, kHexaFailureTables, config);
//   state.stopped[2] = true;                    // failure detected: this very cycle
//   hexa.mix(state, command, dt, result);       // mixes with kHexaFailureTables[2]
//
// No stopped rotor: the healthy tables; one: its failure table (whose Mixer also holds that
// rotor at lo = hi = 0); two or more: the healthy tables with the stopped ones at 0, as a
// plain Mixer does. clip and px4 gain most from it: their tables decide what they deliver.
// The prioritized algorithm needs no failure table (its optimum is exact for any bounds);
// with it the failure tables only change the tie-break. Only Mixer's public API is used.
#pragma once

#include <cstddef>
#include <utility>

#include "mixer/config.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/mix.hpp"
#include "mixer/result.hpp"
#include "mixer/state.hpp"
#include "mixer/tables.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// The index of the only stopped rotor; -1 when none is stopped, -2 when more than one are.
template <int N>
constexpr int single_stopped(const bool (&stopped)[N]) {
  int found = -1;
  for (int i = 0; i < N; ++i) {
    if (stopped[i]) {
      found = found == -1 ? i : -2;
    }
  }
  return found;
}

template <int N, int M>
class FailoverMixer {
 public:
  // healthy: the airframe's tables; failure[i]: the tables with rotor i failed. All must
  // outlive the FailoverMixer (generated tables are static), as for Mixer.
  FailoverMixer(const MixerTables<N, M>& healthy, const MixerTables<N, M> (&failure)[N],
                const MixerConfig& config = MixerConfig{})
      : FailoverMixer(healthy, failure, config, std::make_index_sequence<N>{}) {}

  // The same config for every table (a cycle must not change behaviour with the table);
  // false if a field was clamped (MIXER_ENSURE), as Mixer::set_config.
  bool set_config(const MixerConfig& config) {
    bool ok = healthy_.set_config(config);
    for (int i = 0; i < N; ++i) {
      ok = failure_[i].set_config(config) && ok;
    }
    return ok;
  }

  const MixerConfig& config() const { return healthy_.config(); }

  // The Mixer this state's stopped mask selects (see the header comment).
  const Mixer<N, M>& selected(const MixerState<N>& state) const {
    const int i = single_stopped(state.stopped);
    return i >= 0 ? failure_[i] : healthy_;
  }

  // One cycle (mix.hpp): the table is chosen from state.stopped as it is now, so a rotor
  // marked stopped before this call is mixed around in this cycle already.
  void mix(MixerState<N>& state, const float (&command)[M], float dt,
           MixResult<N, M>& result) const {
    selected(state).mix(state, command, dt, result);
  }

 private:
  template <std::size_t... I>
  FailoverMixer(const MixerTables<N, M>& healthy, const MixerTables<N, M> (&failure)[N],
                const MixerConfig& config, std::index_sequence<I...>)
      : healthy_(healthy, config), failure_{Mixer<N, M>(failure[I], config)...} {}

  Mixer<N, M> healthy_;
  Mixer<N, M> failure_[N];
};

MIXER_FP_STRICT_END
}  // namespace mixer
