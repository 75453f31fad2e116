// Internal to the engines of bind_mixer_run.cpp (mixer_engine.hpp): the row loop of mix_one
// and mix_batch on a built Mixer<N, M>, N in [1, 16] and M the width 4 or 6. It runs without
// the GIL: it reads the commands (float32 or float64, row-major) and writes the result
// arrays in place.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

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

// A float64 entry as float32: finite values beyond the float range saturate, so 1e300 is a
// clamped demand and not an invalid entry; inf and NaN stay (a NaN fails the compare).
// Bit operations and compares, inline (std::fmin and std::fmax were two calls per entry).
inline float to_float(double v) {
  const double size = std::fabs(v);
  return static_cast<float>(size > 3.4e38 && size < HUGE_VAL ? std::copysign(3.4e38, v) : v);
}

// The rows on the Mixer, from `store_state` (a store's state, copied: previous and
// initialised come back updated); m table columns, column[j] the Mixer's of column j.
template <int N, int M>
void run_rows(const mixer::Mixer<N, M>& mixer, int m, const int (&column)[M],
              mixer::MixerState<kRotors>& store_state, const Rows& rows) {
  const Rows r = rows;  // a local copy: its pointers stay in registers across the stores
  mixer::MixerState<N> state;
  std::memcpy(state.previous, store_state.previous, sizeof state.previous);
  std::memcpy(state.stopped, store_state.stopped, sizeof state.stopped);
  state.initialised = store_state.initialised;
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
        command[column[j]] = r.commands32 != nullptr ? r.commands32[row + j]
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
        const int c = column[j];
        r.achieved[row + j] = o.achieved[c], r.unallocated[row + j] = o.unallocated[c];
        r.saturation[row + j] = o.saturation[c];
      }
    }
    r.flags[k] = o.flags;
  }
  std::memcpy(store_state.previous, state.previous, sizeof state.previous);
  store_state.initialised = state.initialised;
}

}  // namespace mixer_binding
