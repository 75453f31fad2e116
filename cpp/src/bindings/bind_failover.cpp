// Binds mixer/failover.hpp as mixer_py._core.FailoverMixer(healthy Mixer, [Mixer per failed
// rotor]): each mix_one mixes with the table the stopped mask selects. N picked at run time
// from 16 instantiations, M the padded six axes (mixer_store.hpp). The FailoverMixer<N, M>
// (N + 1 Mixers of up to ~8 KB, and the tables they point to) is built once, on the heap, by
// the constructor: a cycle costs one mix, not N + 1 table set-ups on the stack.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "failover_engine.hpp"
#include "mixer_store.hpp"

namespace py = pybind11;
using mixer_binding::require;
using mixer_binding::Store;
using mixer_binding::failover::Engine;
using mixer_binding::failover::engines_built;
using mixer_binding::failover::kBuild;
using mixer_binding::failover::M;  // padded (mixer_store.hpp)
using mixer_binding::failover::Out;
using namespace pybind11::literals;  // "name"_a

namespace {

struct Failover {  // healthy: config, state (stopped mask), n, m, axes; engine: its tables
  Store healthy;
  std::unique_ptr<const Engine> engine;
};

Failover make_failover(const Store& healthy, const std::vector<Store>& failure) {
  const bool alike = std::all_of(failure.begin(), failure.end(), [&](const Store& t) {
    return t.n == healthy.n && t.m == healthy.m && std::equal(t.axis, t.axis + t.m, healthy.axis);
  });
  require(alike && failure.size() == static_cast<std::size_t>(healthy.n),
          "need N = " + std::to_string(healthy.n) + " failure tables with the healthy axes");
  return Failover{healthy, kBuild[static_cast<std::size_t>(healthy.n - 1)](healthy, failure)};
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
  f.engine->run(f.healthy, command, float(dt), r);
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
  c.def_static("_builds", [] { return engines_built; }, "FailoverMixer<N, M>s built so far");
}
