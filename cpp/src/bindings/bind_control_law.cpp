// Binds mixer_sim/control_law.hpp as mixer_py._core.ControlLaw: the closed loop's
// controller cycle in C++ (sim/loop.py builds it from a sim.controller.Controller). The
// Python law (sim/control_law.py) is the oracle. Arguments are checked here (ValueError).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <optional>
#include <stdexcept>
#include <vector>

#include "mixer_sim/control_law.hpp"

namespace py = pybind11;

namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Int8s = py::array_t<signed char, py::array::c_style | py::array::forcecast>;
using Model = mixer_sim::ControlModel<double>;

void check(bool condition, const char* message) {
  if (!condition) throw std::invalid_argument(message);
}

struct PyControlLaw {
  Model model{};
  mixer_sim::ControlMemory<double> memory{};
  mixer_sim::ControlTarget<double> target{};

  PyControlLaw(double mass, double gravity, const std::array<double, 9>& inertia,
               const std::array<double, 14>& gains, const std::vector<int>& source,
               const std::vector<double>& inverse_scale, const std::array<int, 6>& sat_index,
               bool fully_actuated, double lateral_force, double yaw_acceleration) {
    const auto axes = static_cast<int>(source.size());
    check(axes >= 1 && axes <= 6 && inverse_scale.size() == source.size(),
          "ControlLaw: 1 to 6 table axes, one inverse scale each");
    const auto& g = gains;
    model = {mass, gravity, {}, {g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], g[8], g[9],
             g[10], g[11], g[12], g[13]}, axes, {}, {}, {}, fully_actuated, lateral_force,
             yaw_acceleration};
    for (int k = 0; k < 9; ++k) model.inertia[k] = inertia[k];
    for (int k = 0; k < axes; ++k) {
      check(source[k] >= 0 && source[k] < 6, "ControlLaw: a source axis is 0 to 5");
      model.source[k] = source[k], model.inverse_scale[k] = inverse_scale[k];
    }
    for (int k = 0; k < 6; ++k) {
      check(sat_index[k] >= -1 && sat_index[k] < axes, "ControlLaw: sat_index -1 to M - 1");
      model.sat_index[k] = sat_index[k];
    }
    check(sat_index[0] >= 0 && sat_index[1] >= 0 && sat_index[2] >= 0 && sat_index[5] >= 0 &&
              (!fully_actuated || (sat_index[3] >= 0 && sat_index[4] >= 0)),
          "ControlLaw: roll, pitch, yaw and thrust needed (fx, fy when fully actuated)");
  }

  void set_target(const std::array<double, 8>& t, std::optional<std::array<double, 4>> q) {
    target = {t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], q.has_value(), {1, 0, 0, 0}};
    if (q) std::copy(q->begin(), q->end(), target.q_fixed);
  }

  // Writes into `command` (M) and `desired` (4) in place: no conversion, so no copy.
  static double* out(py::array& a, py::ssize_t size) {
    check(a.ndim() == 1 && a.size() == size && a.dtype().is(py::dtype::of<double>()) &&
              a.writeable() && (a.flags() & py::array::c_style),
          "ControlLaw.step: command (M) and desired (4) must be writeable contiguous float64");
    return static_cast<double*>(a.mutable_data());
  }

  void step(const Doubles& state, double dt, py::array command, py::array desired) {
    check(state.ndim() == 1 && state.size() >= 13, "ControlLaw.step: state has 13 + N entries");
    double* c = out(command, model.axes);
    double* d = out(desired, 4);
    mixer_sim::control_step(model, memory, state.data(), target, dt, c);
    std::copy(memory.desired, memory.desired + 4, d);
  }

  void set_saturation(const Int8s& saturation, const Int8s& motor_limit) {
    check(saturation.ndim() == 1 && saturation.size() == model.axes && motor_limit.ndim() == 1,
          "ControlLaw.set_saturation: saturation (M) and motor_limit (N)");
    mixer_sim::set_windup_flags(model, memory, saturation.data(), motor_limit.data(),
                                static_cast<int>(motor_limit.size()));
  }
};

}  // namespace

void bind_control_law(py::module_& m) {
  py::class_<PyControlLaw>(m, "ControlLaw", "sim.control_law.control_step in C++")
      .def(py::init<double, double, const std::array<double, 9>&, const std::array<double, 14>&,
                    const std::vector<int>&, const std::vector<double>&,
                    const std::array<int, 6>&, bool, double, double>(),
           py::arg("mass"), py::arg("gravity"), py::arg("inertia"), py::arg("gains"),
           py::arg("source"), py::arg("inverse_scale"), py::arg("sat_index"),
           py::arg("fully_actuated"), py::arg("lateral_force"), py::arg("yaw_acceleration"))
      .def("set_target", &PyControlLaw::set_target, py::arg("target"), py::arg("q_fixed"))
      .def("step", &PyControlLaw::step, py::arg("state"), py::arg("dt"), py::arg("command"),
           py::arg("desired"))
      .def("set_saturation", &PyControlLaw::set_saturation, py::arg("saturation"),
           py::arg("motor_limit"))
      .def_property_readonly("velocity_integral",
                             [](const PyControlLaw& c) {
                               const double* i = c.memory.velocity_integral;
                               return std::array<double, 3>{i[0], i[1], i[2]};
                             })
      .def_property_readonly("rate_integral", [](const PyControlLaw& c) {
        const double* i = c.memory.rate_integral;
        return std::array<double, 3>{i[0], i[1], i[2]};
      });
}
