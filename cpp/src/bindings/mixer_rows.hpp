// Internal to bind_mixer_run.cpp: the row loop of mix_one and mix_batch on a Mixer's store
// (mixer_store.hpp), one per (N, M) with N in [1, 16] and M the width 4 or 6. N and M are
// template parameters in C++, so the 32 loops are instantiated in four translation units
// (bind_mixer_rows_*.cpp, eight each), which the two cores build in parallel and which
// bind_mixer_run.cpp picks from by (width, n). The loop runs without the GIL: it reads the
// commands (float32 or float64, row-major) and writes the result arrays in place.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

#include "mixer/mix.hpp"
#include "mixer_store.hpp"

namespace mixer_binding {

struct Rows {  // K commands in (one of the two pointers), K results out, row-major, m axes
  const float* commands32;
  const double* commands64;
  py::ssize_t count;
  float dt;
  float *outputs, *thrust, *achieved, *unallocated;
  std::int8_t *saturation, *motor_limit;
  std::uint32_t* flags;
};

using RunRows = void (*)(Store&, const Rows&);
using RowTable = std::array<RunRows, 8>;

// A float64 entry as float32: finite values beyond the float range saturate, so 1e300 is a
// clamped demand and not an invalid entry; inf and NaN stay (a NaN fails the compare).
// Bit operations and compares, inline (std::fmin and std::fmax were two calls per entry).
inline float to_float(double v) {
  const double size = std::fabs(v);
  return static_cast<float>(size > 3.4e38 && size < HUGE_VAL ? std::copysign(3.4e38, v) : v);
}

template <int N, int M>
void run_rows(Store& s, const Rows& rows) {
  const Rows r = rows;  // a local copy: its pointers stay in registers across the stores
  mixer::MixerTables<N, M> t{};
  for (int c = 0; c < M; ++c) {  // the padded table's columns, as mixer_store.hpp says
    const int a = s.padded[c];
    t.axes[c] = static_cast<mixer::Axis>(a), t.scales[c] = s.t.scales[a];
    for (int i = 0; i < N; ++i) t.mix[i][c] = s.t.mix[i][a];
    std::memcpy(t.effectiveness[c], s.t.effectiveness[a], sizeof t.effectiveness[c]);
  }
  std::memcpy(t.output_min, s.t.output_min, sizeof t.output_min);
  std::memcpy(t.output_max, s.t.output_max, sizeof t.output_max);
  const mixer::Mixer<N, M> mixer(t, s.config);
  mixer::MixerState<N> state;
  std::memcpy(state.previous, s.state.previous, sizeof state.previous);
  std::memcpy(state.stopped, s.state.stopped, sizeof state.stopped);
  state.initialised = s.state.initialised;
  const int m = s.m;
  const bool whole = m == M;  // no padded column: the Mixer's columns are the table's
  mixer::MixResult<N, M> o{};
  float command[M] = {};  // padded columns stay 0
  for (py::ssize_t k = 0; k < r.count; ++k) {
    const py::ssize_t row = k * m;
    if (r.commands32 != nullptr && whole) {
      std::memcpy(command, r.commands32 + row, sizeof command);
    } else if (whole) {
      for (int j = 0; j < M; ++j) command[j] = to_float(r.commands64[row + j]);
    } else {
      for (int j = 0; j < m; ++j) {
        command[s.column[j]] = r.commands32 != nullptr ? r.commands32[row + j]
                                                       : to_float(r.commands64[row + j]);
      }
    }
    mixer.mix(state, command, r.dt, o);
    std::memcpy(r.outputs + k * N, o.outputs, sizeof o.outputs);
    std::memcpy(r.thrust + k * N, o.thrust, sizeof o.thrust);
    std::memcpy(r.motor_limit + k * N, o.motor_limit, sizeof o.motor_limit);
    if (whole) {
      std::memcpy(r.achieved + row, o.achieved, sizeof o.achieved);
      std::memcpy(r.unallocated + row, o.unallocated, sizeof o.unallocated);
      std::memcpy(r.saturation + row, o.saturation, sizeof o.saturation);
    } else {
      for (int j = 0; j < m; ++j) {
        const int c = s.column[j];
        r.achieved[row + j] = o.achieved[c], r.unallocated[row + j] = o.unallocated[c];
        r.saturation[row + j] = o.saturation[c];
      }
    }
    r.flags[k] = o.flags;
  }
  std::memcpy(s.state.previous, state.previous, sizeof state.previous);
  s.state.initialised = state.initialised;
}

// The loops of N = First .. First + 7 for one M (one translation unit each).
template <int M, int First, std::size_t... I>
RowTable row_table(std::index_sequence<I...>) {
  return {{&run_rows<First + static_cast<int>(I), M>...}};
}
RowTable rows_4_small();  // M = 4, N = 1..8: bind_mixer_rows_4a.cpp
RowTable rows_4_large();  // M = 4, N = 9..16: bind_mixer_rows_4b.cpp
RowTable rows_6_small();  // M = 6, N = 1..8: bind_mixer_rows_6a.cpp
RowTable rows_6_large();  // M = 6, N = 9..16: bind_mixer_rows_6b.cpp

}  // namespace mixer_binding
