// Internal to bind_failover.cpp: what a Python FailoverMixer builds once, at construction,
// for its N: the tables copied out of the Mixer stores and the FailoverMixer<N, M> that
// points to them, together on the heap (they must not move). Engine hides N from the caller.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "mixer/failover.hpp"
#include "mixer_store.hpp"

namespace mixer_binding::failover {

constexpr int M = mixer::kMaxAxes;  // padded (mixer_store.hpp)
template <int N>
void copy_tables(const Store& s, mixer::MixerTables<N, M>& t) {
  std::memcpy(t.axes, s.t.axes, sizeof t.axes), std::memcpy(t.scales, s.t.scales, sizeof t.scales);
  for (int i = 0; i < N; ++i) {
    std::memcpy(t.mix[i], s.t.mix[i], sizeof t.mix[i]);
    t.output_min[i] = s.t.output_min[i], t.output_max[i] = s.t.output_max[i];
    for (int j = 0; j < M; ++j) t.effectiveness[j][i] = s.t.effectiveness[j][i];
  }
}

struct Out {  // one cycle's result, unpadded: outputs, thrust, motor_limit n; the others m
  float *outputs, *thrust, *achieved, *unallocated;
  std::int8_t *saturation, *motor_limit;
  std::uint32_t flags;
};

struct Engine {  // a built FailoverMixer<N, M>, N hidden
  virtual ~Engine() = default;
  virtual void run(Store& s, const float (&command)[M], float dt, Out& r) const = 0;
};
// FailoverMixer._builds(): what tests/test_failure_tables.py counts to see mix_one build none.
inline std::size_t engines_built = 0;

template <int N>
struct Tables {  // a base, so the tables exist before the FailoverMixer that points to them
  mixer::MixerTables<N, M> healthy{}, failure[N] = {};
  Tables(const Store& h, const std::vector<Store>& f) {
    copy_tables(h, healthy);
    for (int i = 0; i < N; ++i) copy_tables(f[static_cast<std::size_t>(i)], failure[i]);
  }
};

template <int N>
struct EngineN final : Engine, Tables<N> {
  const mixer::FailoverMixer<N, M> mixers;  // the healthy config for every table
  EngineN(const Store& h, const std::vector<Store>& f)
      : Tables<N>(h, f), mixers(this->healthy, this->failure, h.config) {
    ++engines_built;
  }
  // One cycle on the store's state (its stopped mask picks the table).
  void run(Store& s, const float (&command)[M], float dt, Out& r) const override {
    mixer::MixerState<N> state;
    std::memcpy(state.previous, s.state.previous, sizeof state.previous);
    std::memcpy(state.stopped, s.state.stopped, sizeof state.stopped);
    state.initialised = s.state.initialised;  // the stopped mask is read-only here
    mixer::MixResult<N, M> o{};
    mixers.mix(state, command, dt, o);
    std::memcpy(s.state.previous, state.previous, sizeof state.previous);
    s.state.initialised = state.initialised;
    std::copy(o.outputs, o.outputs + N, r.outputs), std::copy(o.thrust, o.thrust + N, r.thrust);
    std::copy(o.motor_limit, o.motor_limit + N, r.motor_limit), r.flags = o.flags;
    for (int j = 0; j < s.m; ++j) {
      const int a = s.axis[j];  // the padded column of table column j
      r.achieved[j] = o.achieved[a], r.unallocated[j] = o.unallocated[a];
      r.saturation[j] = o.saturation[a];
    }
  }
};

using Build = std::unique_ptr<const Engine> (*)(const Store&, const std::vector<Store>&);
template <int N>
std::unique_ptr<const Engine> build(const Store& h, const std::vector<Store>& f) {
  return std::make_unique<const EngineN<N>>(h, f);
}
template <std::size_t... I>
constexpr std::array<Build, sizeof...(I)> dispatch_table(std::index_sequence<I...>) {
  return {{&build<static_cast<int>(I) + 1>...}};
}
inline constexpr auto kBuild = dispatch_table(std::make_index_sequence<kRotors>{});

}  // namespace mixer_binding::failover
