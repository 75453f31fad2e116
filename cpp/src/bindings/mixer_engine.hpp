// Internal to bind_mixer_run.cpp and bind_mixer_tables.cpp: a store's engine
// (mixer_store.hpp), the Mixer<N, M> built once from its tables (N in [1, 16], M the width 4
// or 6) that runs the row loop (mixer_rows.hpp) of every call. The engine and its tables are
// on the heap, held by the Python object (the Mixer points to its tables: they must not
// move). N and M are template parameters in C++, so the 32 engines are instantiated in four
// translation units (bind_mixer_rows_*.cpp, eight each), which the two cores build in
// parallel and which build_engine picks from by (width, n).
#pragma once

#include <array>
#include <cstring>
#include <memory>
#include <utility>

#include "mixer/mix.hpp"
#include "mixer_rows.hpp"
#include "mixer_store.hpp"

namespace mixer_binding {

struct RowEngine {  // a built Mixer<N, M>, N and M hidden
  virtual ~RowEngine() = default;
  virtual void set_config(const mixer::MixerConfig& config) = 0;
  // run_rows (mixer_rows.hpp) on the Mixer, from and back to `state` (a store's, copied).
  virtual void run(mixer::MixerState<kRotors>& state, const Rows& rows) const = 0;
};

using Build = std::shared_ptr<RowEngine> (*)(const Store&);
using BuildTable = std::array<Build, 8>;

template <int N, int M>
struct Padded {  // a base, so the tables exist before the Mixer that points to them
  mixer::MixerTables<N, M> t{};
  int m;               // the store's: its table columns, and the Mixer's column of each
  int column[M] = {};  // (as mixer_store.hpp says); m = M: the Mixer's are the table's
  explicit Padded(const Store& s) : m(s.m) {
    for (int c = 0; c < M; ++c) {
      const int a = s.padded[c];
      t.axes[c] = static_cast<mixer::Axis>(a), t.scales[c] = s.t.scales[a];
      for (int i = 0; i < N; ++i) t.mix[i][c] = s.t.mix[i][a];
      std::memcpy(t.effectiveness[c], s.t.effectiveness[a], sizeof t.effectiveness[c]);
    }
    std::memcpy(t.output_min, s.t.output_min, sizeof t.output_min);
    std::memcpy(t.output_max, s.t.output_max, sizeof t.output_max);
    std::memcpy(column, s.column, sizeof column);
  }
};

template <int N, int M>
struct RowEngineNM final : RowEngine, Padded<N, M> {
  mixer::Mixer<N, M> mixer;
  explicit RowEngineNM(const Store& s) : Padded<N, M>(s), mixer(this->t, s.config) {
    ++mixers_built;
  }
  void set_config(const mixer::MixerConfig& config) override { mixer.set_config(config); }
  void run(mixer::MixerState<kRotors>& state, const Rows& rows) const override {
    run_rows(mixer, this->m, this->column, state, rows);
  }
};

template <int N, int M>
std::shared_ptr<RowEngine> build(const Store& s) {
  return std::make_shared<RowEngineNM<N, M>>(s);
}

// The engines of N = First .. First + 7 for one M (one translation unit each).
template <int M, int First, std::size_t... I>
BuildTable build_table(std::index_sequence<I...>) {
  return {{&build<First + static_cast<int>(I), M>...}};
}
BuildTable rows_4_small();  // M = 4, N = 1..8: bind_mixer_rows_4a.cpp
BuildTable rows_4_large();  // M = 4, N = 9..16: bind_mixer_rows_4b.cpp
BuildTable rows_6_small();  // M = 6, N = 1..8: bind_mixer_rows_6a.cpp
BuildTable rows_6_large();  // M = 6, N = 9..16: bind_mixer_rows_6b.cpp

}  // namespace mixer_binding
