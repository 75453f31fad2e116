// Binds mixer/failover.hpp as mixer_py._core.FailoverMixer(healthy Mixer, [Mixer per failed
// rotor]): each mix_one mixes with the table the stopped mask selects. As bind_mixer_run.cpp:
// N picked at run time from 12 instantiations, M the padded six axes (mixer_store.hpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "mixer/failover.hpp"
#include "mixer_store.hpp"

namespace py = pybind11;
using mixer_binding::kRotors;
using mixer_binding::require;
using mixer_binding::Store;
using namespace pybind11::literals;  // "name"_a

namespace {

constexpr int M = mixer::kMaxAxes;  // padded (mixer_store.hpp)
struct Failover {  // healthy: tables, config, state (stopped mask); failure[i]: rotor i failed
  Store healthy;
  std::vector<Store> failure;
};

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

// One cycle of FailoverMixer<N, M> on the store's state (its stopped mask picks the table).
template <int N>
void run_one(Failover& f, const float (&command)[M], float dt, Out& r) {
  mixer::MixerTables<N, M> healthy{}, failure[N] = {};
  copy_tables(f.healthy, healthy);
  for (int i = 0; i < N; ++i) copy_tables(f.failure[static_cast<std::size_t>(i)], failure[i]);
  const mixer::FailoverMixer<N, M> mixer(healthy, failure, f.healthy.config);
  mixer::MixerState<N> state;
  std::memcpy(state.previous, f.healthy.state.previous, sizeof state.previous);
  std::memcpy(state.stopped, f.healthy.state.stopped, sizeof state.stopped);
  state.initialised = f.healthy.state.initialised;  // the stopped mask is read-only here
  mixer::MixResult<N, M> o{};
  mixer.mix(state, command, dt, o);
  std::memcpy(f.healthy.state.previous, state.previous, sizeof state.previous);
  f.healthy.state.initialised = state.initialised;
  std::copy(o.outputs, o.outputs + N, r.outputs), std::copy(o.thrust, o.thrust + N, r.thrust);
  std::copy(o.motor_limit, o.motor_limit + N, r.motor_limit), r.flags = o.flags;
  for (int j = 0; j < f.healthy.m; ++j) {
    const int a = f.healthy.axis[j];  // the padded column of table column j
    r.achieved[j] = o.achieved[a], r.unallocated[j] = o.unallocated[a];
    r.saturation[j] = o.saturation[a];
  }
}

using RunOne = void (*)(Failover&, const float (&)[M], float, Out&);
template <std::size_t... I>
constexpr std::array<RunOne, sizeof...(I)> dispatch_table(std::index_sequence<I...>) {
  return {{&run_one<static_cast<int>(I) + 1>...}};
}
constexpr auto kRunOne = dispatch_table(std::make_index_sequence<kRotors>{});
Failover make_failover(const Store& healthy, const std::vector<Store>& failure) {
  const bool alike = std::all_of(failure.begin(), failure.end(), [&](const Store& t) {
    return t.n == healthy.n && t.m == healthy.m && std::equal(t.axis, t.axis + t.m, healthy.axis);
  });
  require(alike && failure.size() == static_cast<std::size_t>(healthy.n),
          "need N = " + std::to_string(healthy.n) + " failure tables with the healthy axes");
  return Failover{healthy, failure};
}

py::object mix_one(Failover& f, const py::object& type, const std::vector<double>& x, double dt) {
  const Store& s = f.healthy;
  require(std::isfinite(dt) && dt >= 0.0, "dt must be finite and >= 0 (s)");
  require(x.size() == static_cast<std::size_t>(s.m), "command needs M = " + std::to_string(s.m));
  float command[M] = {};
  for (std::size_t j = 0; j < x.size(); ++j) {  // finite values saturate, as Mixer's mix_one
    const double v = std::isfinite(x[j]) ? std::fmax(-3.4e38, std::fmin(x[j], 3.4e38)) : x[j];
    command[s.axis[j]] = static_cast<float>(v);
  }
  py::array_t<float> out(s.n), thrust(s.n), achieved(s.m), unallocated(s.m);
  py::array_t<std::int8_t> saturation(s.m), motor_limit(s.n);
  Out r{out.mutable_data(), thrust.mutable_data(), achieved.mutable_data(),
        unallocated.mutable_data(), saturation.mutable_data(), motor_limit.mutable_data(), 0u};
  kRunOne[static_cast<std::size_t>(s.n - 1)](f, command, float(dt), r);
  return type(out, thrust, achieved, unallocated, saturation, motor_limit, py::int_(r.flags));
}

}  // namespace

void bind_failover(py::module_& m) {
  const py::object one = m.attr("MixOutput");  // bind_mixer registers it first
  py::class_<Failover> c(m, "FailoverMixer", "mixer/failover.hpp: healthy and failure tables");
  c.def(py::init(&make_failover), "healthy"_a, "failure"_a);
  c.def("mix_one", [one](Failover& f, const std::vector<double>& x, double dt) {
    return mix_one(f, one, x, dt);
  }, "command"_a, "dt"_a = 0.0);  // fmt: skip
  c.def("reset", [](Failover& f) { f.healthy.state.reset(); });
  c.def("set_stopped", [](Failover& f, const std::vector<bool>& stop) {
    require(stop.size() == static_cast<std::size_t>(f.healthy.n), "stopped needs N entries");
    std::copy(stop.begin(), stop.end(), f.healthy.state.stopped);
  }, "mask"_a);  // fmt: skip
}
