// Internal to the bindings of mixer/mix.hpp (bind_mixer*.cpp): what one Python Mixer owns,
// and the two steps the class registration (bind_mixer.cpp) calls: building the store from
// numpy tables (bind_mixer_tables.cpp) and running cycles on it (bind_mixer_run.cpp). A table
// of m <= 4 axes runs as Mixer<N, 4> (the 4-axis fast paths), one of 5 or 6 as Mixer<N, 6>;
// absent axes are zero columns, which add exact zeros and which PX4's desaturation skips
// (|v| < FLT_EPSILON), so results equal those of Mixer<N, m> (tests/test_cpp_mixer_no_heap.py
// checks it). User input is validated in these files and raises ValueError.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "mixer/config.hpp"
#include "mixer/state.hpp"
#include "mixer/tables.hpp"

namespace mixer_binding {

namespace py = pybind11;
using Shape = std::vector<py::ssize_t>;
using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Floats = py::array_t<float, py::array::c_style | py::array::forcecast>;

constexpr int kRotors = mixer::kMaxRotors;  // largest N bound (16, the header's)

// The Mixer<N, M> of a store, built once from its tables (mixer_engine.hpp): a cycle
// costs the mixing only, not the table set-up (most of a prioritized call when it was not).
struct RowEngine;
// Mixer._builds(): what tests/test_cpp_mixer_binding.py counts to see mix_one build none.
inline std::size_t mixers_built = 0;

struct Store {  // what one Python Mixer owns; the row loop works on a copy of its state
  int n = 0, m = 0;
  int axis[mixer::kMaxAxes] = {};  // Axis value (= padded column) of each of the m table columns
  int width = 0;                     // M of the Mixer<N, M> that runs: 4 if m <= 4, else 6
  int padded[mixer::kMaxAxes] = {};  // Axis value of each of its width columns, in order
  int column[mixer::kMaxAxes] = {};  // its column of each of the m table columns
  mixer::MixerTables<kRotors, mixer::kMaxAxes> t{};  // padded: rows 0..n-1, all six columns
  mixer::MixerConfig config;
  mixer::MixerState<kRotors> state;
  py::object spare;  // the last result block, reused once unreferenced (bind_mixer_run.cpp)
  std::shared_ptr<RowEngine> engine;  // built by make_store for config; configure() keeps it so
};

// Raises ValueError("Mixer: <message>") unless ok.
inline void require(bool ok, const std::string& message) {
  if (!ok) throw py::value_error("Mixer: " + message);
}

// The Mixer's constructor: axes (M names), mix (N, M), effectiveness (M, N), output_min and
// output_max (N,), scales (M,) or None; all checked, converted to float32 and padded.
Store make_store(const std::vector<std::string>& axes, const Doubles& mix, const Doubles& eff,
                 const Doubles& out_min, const Doubles& out_max, const py::object& scales);

// The engine of the store's (width, n) for its tables and config (bind_mixer_run.cpp).
std::shared_ptr<RowEngine> build_engine(const Store& s);

// Stores a validated config and applies it to the engine: in place (Mixer::set_config) unless
// a running cycle or a FailoverMixer's copy of the store holds it too; then a new one.
void configure(Store& s, const mixer::MixerConfig& config);

// One cycle (ndim 1) or K cycles (ndim 2) as `type` (MixOutput or MixBatch), GIL released;
// dt in s. Updates s.state.
py::object run(Store& s, const py::object& type, const py::handle& commands, double dt,
               int ndim);

// The prioritized allocator's settings as properties of the Mixer class
// (bind_mixer_prioritized.cpp; docs/prioritized.md section 2).
void bind_prioritized(py::class_<Store>& c);

}  // namespace mixer_binding
