// Binds mixer/mix.hpp as mixer_py._core.Mixer: a mixer built at run time from numpy tables
// (docs/mixer.md), N in [1, 16] rotors and M in [1, 6] axes, with its result types MixOutput
// and MixBatch. The store it wraps, its construction and its cycles: mixer_store.hpp. A
// violated MIXER_ENSURE precondition (ensure.hpp) raises ValueError, as user input does.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <string>
#include <vector>

#include "mixer/config.hpp"
#include "mixer/ensure.hpp"
#include "mixer/types.hpp"
#include "mixer_store.hpp"

namespace py = pybind11;
using mixer_binding::require;
using mixer_binding::Store;
using namespace pybind11::literals;  // "name"_a

namespace {

const char* const kAlgorithms[4] = {"clip", "px4", "px4-ca", "prioritized"};  // by value

void set_stopped(Store& s, const py::object& mask) {
  std::vector<bool> stop(static_cast<std::size_t>(s.n));
  if (py::isinstance<py::int_>(mask) && !py::isinstance<py::bool_>(mask)) {
    const long long bits = mask.cast<long long>();
    require(bits >= 0 && bits < (1LL << s.n), "a stopped bit mask must be in [0, 2**N)");
    for (std::size_t i = 0; i < stop.size(); ++i) stop[i] = (bits >> i) & 1;
  } else {
    stop = mask.cast<std::vector<bool>>();
    require(stop.size() == static_cast<std::size_t>(s.n),
            "stopped needs N = " + std::to_string(s.n) + " entries");
  }
  for (int i = 0; i < s.n; ++i) s.state.stopped[i] = stop[static_cast<std::size_t>(i)];
}

template <float mixer::MixerConfig::*Field>
void float_property(py::class_<Store>& c, const char* name, const char* doc) {
  c.def_property(
      name, [](const Store& s) { return s.config.*Field; },
      [](Store& s, float value) {
        mixer::MixerConfig config = s.config;
        config.*Field = value;
        mixer::validate_config(config);  // the installed MIXER_ENSURE handler raises
        mixer_binding::configure(s, config);
      },
      doc);
}

}  // namespace

void bind_mixer(py::module_& m) {
  mixer::set_ensure_handler([](const char*, const char* message) { require(false, message); });
  const py::object namedtuple = py::module_::import("collections").attr("namedtuple");
  const auto fields = py::make_tuple("outputs", "thrust", "achieved", "unallocated", "saturation",
                                     "motor_limit", "flags");
  const py::object one = namedtuple("MixOutput", fields, "module"_a = m.attr("__name__"));
  const py::object batch = namedtuple("MixBatch", fields, "module"_a = m.attr("__name__"));
  m.attr("MixOutput") = one;
  m.attr("MixBatch") = batch;

  py::class_<Store> c(m, "Mixer", "C++ mixer (docs/mixer.md): N in [1, 16], M in [1, 6]");
  c.def(py::init(&mixer_binding::make_store), "axes"_a, "mix"_a, "effectiveness"_a,
        "output_min"_a, "output_max"_a, "scales"_a = py::none());
  c.def(
      "mix_one",
      [one](Store& s, const py::handle& x, double dt) {
        return mixer_binding::run(s, one, x, dt, 1);
      },
      "command"_a, "dt"_a = 0.0);
  c.def(
      "mix_batch",
      [batch](Store& s, const py::handle& x, double dt) {
        return mixer_binding::run(s, batch, x, dt, 2);
      },
      "commands"_a, "dt"_a = 0.0);
  c.def("reset", [](Store& s) { s.state.reset(); });
  c.def("set_stopped", &set_stopped, "mask"_a);
  c.def_property_readonly("stopped", [](const Store& s) {
    return std::vector<bool>(s.state.stopped, s.state.stopped + s.n);
  });
  c.def_property_readonly("rotor_count", [](const Store& s) { return s.n; });
  c.def_property_readonly("axis_count", [](const Store& s) { return s.m; });
  c.def_property_readonly(
      "instance_axes", [](const Store& s) { return s.width; },
      "M of the Mixer<N, M> that runs: 4 for tables of at most 4 axes, else 6");
  c.def_property(
      "algorithm", [](const Store& s) { return kAlgorithms[static_cast<int>(s.config.algorithm)]; },
      [](Store& s, const std::string& a) {
        int k = 0;
        while (k < 4 && a != kAlgorithms[k]) ++k;
        require(k < 4, "algorithm must be 'clip', 'px4', 'px4-ca' or 'prioritized'");
        mixer::MixerConfig config = s.config;
        config.algorithm = static_cast<mixer::Algorithm>(k);
        mixer_binding::configure(s, config);
      });
  c.def_property(
      "airmode", [](const Store& s) { return static_cast<int>(s.config.airmode); },
      [](Store& s, int a) {
        require(a >= 0 && a <= 2, "airmode must be 0, 1 or 2");
        mixer::MixerConfig config = s.config;
        config.airmode = static_cast<mixer::Airmode>(a);
        mixer_binding::configure(s, config);
      });
  using Config = mixer::MixerConfig;
  float_property<&Config::thrust_model_factor>(c, "thrust_model_factor", "f, [0, 1]");
  float_property<&Config::idle>(c, "idle", "idle motor command y_idle, [0, 1)");
  float_property<&Config::slew_rate>(c, "slew_rate", "motor command units per second; 0 = off");
  float_property<&Config::yaw_headroom>(c, "yaw_headroom", "px4 mix_yaw headroom, [0, 1]");
  c.def_static(
      "_builds", [] { return mixer_binding::mixers_built; }, "Mixer<N, M>s built so far");
  mixer_binding::bind_prioritized(c);  // budget, yaw_reserve, order: bind_mixer_prioritized.cpp
}
