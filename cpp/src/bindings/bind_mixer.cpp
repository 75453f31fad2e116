// Binds mixer/mix.hpp: a mixer built at run time from numpy tables (docs/mixer.md).
// N is a template parameter in C++, so one row loop is stamped out per N in [1, 12] and
// picked from a table of 12 function pointers. M in [1, 6] is handled at run time: every
// table is padded to the six axes roll..thrust with zero columns for the absent ones, which
// adds exact zeros and which PX4's desaturation skips (|v| < FLT_EPSILON), so results equal
// those of Mixer<N, M> (tests/test_cpp_mixer_no_heap.py checks it). 72 (N, M) instantiations
// of the Eigen code took about 80 s to compile on a 2-core machine, these 12 about 40 s.
// User input is validated here and raises ValueError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "mixer/mix.hpp"

namespace py = pybind11;
using mixer::kMaxAxes;
using Shape = std::vector<py::ssize_t>;
using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Floats = py::array_t<float, py::array::c_style | py::array::forcecast>;
using namespace pybind11::literals;  // "name"_a

namespace {

constexpr int kRotors = 12;  // largest N bound; each N is one instantiation (~3 s to build)
const char* const kAxisNames[kMaxAxes] = {"roll", "pitch", "yaw", "fx", "fy", "thrust"};
const char* const kAlgorithms[3] = {"clip", "px4", "px4-ca"};  // by mixer::Algorithm value

struct Store {  // what one Python Mixer owns; the row loop works on a private copy
  int n = 0, m = 0;
  int axis[kMaxAxes] = {};  // Axis value (= padded column) of each of the m table columns
  mixer::MixerTables<kRotors, kMaxAxes> t{};  // padded: rows 0..n-1, all six columns
  mixer::MixerConfig config;
  mixer::MixerState<kRotors> state;
};

struct Rows {  // K commands in, K results out, row-major
  const float* commands;
  py::ssize_t count;
  float dt;
  float *outputs, *thrust, *achieved, *unallocated;
  std::int8_t *saturation, *motor_limit;
  std::uint32_t* flags;
};

template <int N>
void run_rows(Store& s, const Rows& r) {
  constexpr int M = kMaxAxes;
  mixer::MixerTables<N, M> t{};
  std::memcpy(t.axes, s.t.axes, sizeof t.axes);
  std::memcpy(t.scales, s.t.scales, sizeof t.scales);
  for (int i = 0; i < N; ++i) {
    std::memcpy(t.mix[i], s.t.mix[i], sizeof t.mix[i]);
    t.output_min[i] = s.t.output_min[i], t.output_max[i] = s.t.output_max[i];
  }
  for (int j = 0; j < M; ++j) {
    std::memcpy(t.effectiveness[j], s.t.effectiveness[j], sizeof t.effectiveness[j]);
  }
  const mixer::Mixer<N, M> mixer(t, s.config);
  mixer::MixerState<N> state;
  std::memcpy(state.previous, s.state.previous, sizeof state.previous);
  std::memcpy(state.stopped, s.state.stopped, sizeof state.stopped);
  state.initialised = s.state.initialised;
  mixer::MixResult<N, M> o{};
  for (py::ssize_t k = 0; k < r.count; ++k) {
    float command[M] = {};
    for (int j = 0; j < s.m; ++j) command[s.axis[j]] = r.commands[k * s.m + j];
    mixer.mix(state, command, r.dt, o);
    std::memcpy(r.outputs + k * N, o.outputs, sizeof o.outputs);
    std::memcpy(r.thrust + k * N, o.thrust, sizeof o.thrust);
    std::memcpy(r.motor_limit + k * N, o.motor_limit, sizeof o.motor_limit);
    for (int j = 0; j < s.m; ++j) {
      r.achieved[k * s.m + j] = o.achieved[s.axis[j]];
      r.unallocated[k * s.m + j] = o.unallocated[s.axis[j]];
      r.saturation[k * s.m + j] = o.saturation[s.axis[j]];
    }
    r.flags[k] = o.flags;
  }
  std::memcpy(s.state.previous, state.previous, sizeof state.previous);
  s.state.initialised = state.initialised;
}

using RunRows = void (*)(Store&, const Rows&);
template <std::size_t... I>
constexpr std::array<RunRows, sizeof...(I)> dispatch_table(std::index_sequence<I...>) {
  return {{&run_rows<static_cast<int>(I) + 1>...}};
}
constexpr auto kRunRows = dispatch_table(std::make_index_sequence<kRotors>{});

void require(bool ok, const std::string& message) {
  if (!ok) throw py::value_error("Mixer: " + message);
}

// float32 commands of shape (M,) or (K, M). Other dtypes are converted; finite values beyond
// the float range saturate, so 1e300 is a clamped demand and not an invalid entry.
Floats as_commands(const py::handle& obj, int m, int ndim) {
  Floats out = py::isinstance<py::array_t<float>>(obj) ? Floats::ensure(obj) : Floats(Shape{0});
  if (!py::isinstance<py::array_t<float>>(obj)) {
    const Doubles d = Doubles::ensure(obj);
    require(bool(d), "commands must be a numeric array");
    out = Floats(Shape(d.shape(), d.shape() + d.ndim()));
    for (py::ssize_t k = 0; k < d.size(); ++k) {
      const double v = d.data()[k];
      const double saturated = std::fmax(-3.4e38, std::fmin(v, 3.4e38));
      out.mutable_data()[k] = static_cast<float>(std::isfinite(v) ? saturated : v);
    }
  }
  const std::string expected = ndim == 1 ? "(M,)" : "(K, M)";
  require(out.ndim() == ndim && out.shape(ndim - 1) == m,
          "commands must have shape " + expected + " with M = " + std::to_string(m));
  return out;
}

// Copies an array of shape (rows,) or (rows, cols) into out[r * stride + c], as float32.
void copy_table(const Doubles& a, const Shape& shape, const char* name, float* out, int stride) {
  std::string text;
  for (const py::ssize_t w : shape) text += (text.empty() ? "" : ", ") + std::to_string(w);
  require(Shape(a.shape(), a.shape() + a.ndim()) == shape,
          std::string(name) + " must have shape (" + text + (shape.size() == 1 ? ",)" : ")"));
  const py::ssize_t cols = shape.size() == 2 ? shape[1] : 1;
  for (py::ssize_t k = 0; k < a.size(); ++k) {
    float& value = out[(k / cols) * stride + k % cols];
    value = static_cast<float>(a.data()[k]);
    require(mixer::is_finite(value), std::string(name) + " must be finite in float32");
  }
}

Store make_store(const std::vector<std::string>& axes, const Doubles& mix, const Doubles& eff,
                 const Doubles& out_min, const Doubles& out_max, const py::object& scales) {
  Store s;
  s.m = static_cast<int>(axes.size());
  require(s.m >= 1 && s.m <= kMaxAxes, "axis count M must be in [1, 6]");
  for (int j = 0, last = -1; j < s.m; ++j) {
    while (++last < kMaxAxes && axes[static_cast<std::size_t>(j)] != kAxisNames[last]) {}
    require(last < kMaxAxes, "axes must be a subset of roll, pitch, yaw, fx, fy, thrust, in order");
    s.axis[j] = last;
  }
  s.n = mix.ndim() == 2 ? static_cast<int>(mix.shape(0)) : 0;
  require(s.n >= 1 && s.n <= kRotors, "mix must have shape (N, M) with N in [1, 12]");
  const py::ssize_t n = s.n, m = s.m;
  mixer::MixerTables<kRotors, kMaxAxes> given{};  // the m given columns first
  copy_table(mix, {n, m}, "mix", &given.mix[0][0], kMaxAxes);
  copy_table(eff, {m, n}, "effectiveness", &given.effectiveness[0][0], kRotors);
  copy_table(out_min, {n}, "output_min", s.t.output_min, 1);
  copy_table(out_max, {n}, "output_max", s.t.output_max, 1);
  const py::object ones = py::module_::import("numpy").attr("ones")(m);
  copy_table(Doubles::ensure(scales.is_none() ? ones : scales), {m}, "scales", given.scales, 1);
  for (int a = 0; a < kMaxAxes; ++a) {
    s.t.axes[a] = static_cast<mixer::Axis>(a), s.t.scales[a] = 1.0f;
  }
  for (int j = 0; j < s.m; ++j) {  // scatter to the padded columns
    for (int i = 0; i < s.n; ++i) {
      s.t.mix[i][s.axis[j]] = given.mix[i][j];
      s.t.effectiveness[s.axis[j]][i] = given.effectiveness[j][i];
    }
    s.t.scales[s.axis[j]] = given.scales[j];
  }
  for (int i = 0; i < s.n; ++i) {
    const float lo = s.t.output_min[i], hi = s.t.output_max[i];
    require(-1.0f <= lo && lo <= hi && hi <= 1.0f, "need -1 <= output_min <= output_max <= 1");
  }
  return s;
}

// One cycle (ndim 1) or K cycles (ndim 2) as `type` (MixOutput or MixBatch), GIL released.
py::object run(Store& s, const py::object& type, const py::handle& commands, double dt,
               int ndim) {
  require(std::isfinite(dt) && dt >= 0.0, "dt must be finite and >= 0 (s)");
  const Floats c = as_commands(commands, s.m, ndim);
  const py::ssize_t k = ndim == 1 ? 1 : c.shape(0);
  const auto shape = [&](int w) { return ndim == 1 ? Shape{w} : Shape{k, w}; };
  py::array_t<float> out(shape(s.n)), thrust(shape(s.n));
  py::array_t<float> achieved(shape(s.m)), unallocated(shape(s.m));
  py::array_t<std::int8_t> saturation(shape(s.m)), motor_limit(shape(s.n));
  py::array_t<std::uint32_t> flags(Shape{k});
  const Rows rows{c.data(), k, static_cast<float>(dt), out.mutable_data(), thrust.mutable_data(),
                  achieved.mutable_data(), unallocated.mutable_data(), saturation.mutable_data(),
                  motor_limit.mutable_data(), flags.mutable_data()};
  Store local = s;
  {
    py::gil_scoped_release release;
    kRunRows[static_cast<std::size_t>(local.n - 1)](local, rows);
  }
  s.state = local.state;
  const py::object f = ndim == 1 ? py::object(py::int_(flags.at(0))) : py::object(flags);
  return type(out, thrust, achieved, unallocated, saturation, motor_limit, f);
}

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
        s.config = config;
      },
      doc);
}

}  // namespace

void bind_mixer(py::module_& m) {
  mixer::set_ensure_handler([](const char*, const char* message) { require(false, message); });
  m.attr("FLAG_INPUT_INVALID") = mixer::kFlagInputInvalid;
  m.attr("FLAG_SLEW_LIMITED") = mixer::kFlagSlewLimited;
  m.attr("FLAG_ENSURE_FAILED") = mixer::kFlagEnsureFailed;
  m.def("thrust_from_command", py::vectorize(mixer::thrust_from_command), py::arg("y"),
        py::arg("f"));
  m.def("command_from_thrust", py::vectorize(mixer::command_from_thrust), py::arg("t"),
        py::arg("f"));
  const py::object namedtuple = py::module_::import("collections").attr("namedtuple");
  const auto fields = py::make_tuple("outputs", "thrust", "achieved", "unallocated", "saturation",
                                     "motor_limit", "flags");
  const py::object one = namedtuple("MixOutput", fields, "module"_a = m.attr("__name__"));
  const py::object batch = namedtuple("MixBatch", fields, "module"_a = m.attr("__name__"));
  m.attr("MixOutput") = one;
  m.attr("MixBatch") = batch;

  py::class_<Store> c(m, "Mixer", "C++ mixer (docs/mixer.md): N in [1, 12], M in [1, 6]");
  c.def(py::init(&make_store), "axes"_a, "mix"_a, "effectiveness"_a, "output_min"_a,
        "output_max"_a, "scales"_a = py::none());
  c.def(
      "mix_one", [one](Store& s, const py::handle& x, double dt) { return run(s, one, x, dt, 1); },
      "command"_a, "dt"_a = 0.0);
  c.def(
      "mix_batch",
      [batch](Store& s, const py::handle& x, double dt) { return run(s, batch, x, dt, 2); },
      "commands"_a, "dt"_a = 0.0);
  c.def("reset", [](Store& s) { s.state.reset(); });
  c.def("set_stopped", &set_stopped, "mask"_a);
  c.def_property_readonly("stopped", [](const Store& s) {
    return std::vector<bool>(s.state.stopped, s.state.stopped + s.n);
  });
  c.def_property_readonly("rotor_count", [](const Store& s) { return s.n; });
  c.def_property_readonly("axis_count", [](const Store& s) { return s.m; });
  c.def_property(
      "algorithm", [](const Store& s) { return kAlgorithms[static_cast<int>(s.config.algorithm)]; },
      [](Store& s, const std::string& a) {
        int k = 0;
        while (k < 3 && a != kAlgorithms[k]) ++k;
        require(k < 3, "algorithm must be 'clip', 'px4' or 'px4-ca'");
        s.config.algorithm = static_cast<mixer::Algorithm>(k);
      });
  c.def_property(
      "airmode", [](const Store& s) { return static_cast<int>(s.config.airmode); },
      [](Store& s, int a) {
        require(a >= 0 && a <= 2, "airmode must be 0, 1 or 2");
        s.config.airmode = static_cast<mixer::Airmode>(a);
      });
  using Config = mixer::MixerConfig;
  float_property<&Config::thrust_model_factor>(c, "thrust_model_factor", "f, [0, 1]");
  float_property<&Config::idle>(c, "idle", "idle motor command y_idle, [0, 1)");
  float_property<&Config::slew_rate>(c, "slew_rate", "motor command units per second; 0 = off");
  float_property<&Config::yaw_headroom>(c, "yaw_headroom", "px4 mix_yaw headroom, [0, 1]");
}
