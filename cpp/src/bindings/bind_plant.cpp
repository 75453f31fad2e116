// Binds mixer_sim/plant.hpp as mixer_py._core.Plant: the simulation's plant step in C++,
// for closed loops that must run many times faster than real time. The wrapped class and
// its checks: plant_wrapper.hpp. The Python model (mixer_py.sim) is the oracle.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include <memory>

#include "plant_wrapper.hpp"

namespace py = pybind11;
using plant_binding::AeroParams;
using plant_binding::Params;
using plant_binding::PyPlant;
using plant_binding::Ref;
using plant_binding::RefMatrix;

void bind_plant(py::module_& m) {
  py::class_<PyPlant>(m, "Plant", "Plant step of mixer_py.sim in C++ (quaternion attitude)")
      .def(py::init([](double mass, double gravity, const RefMatrix& inertia, const RefMatrix& B,
                       const RefMatrix& axes, const Ref& wmin, const Ref& wmax, const Ref& tau,
                       const Ref& reversible, double f) {
             return std::make_unique<PyPlant>(
                 Params{mass, gravity, f, inertia, B, axes, wmin, wmax, tau, reversible});
           }),
           py::arg("mass"), py::arg("gravity"), py::arg("inertia"), py::arg("B_wrench_u"),
           py::arg("rotor_momentum_axes"), py::arg("omega_min"), py::arg("omega_max"),
           py::arg("time_constant"), py::arg("reversible"), py::arg("thrust_model_factor"))
      .def_property_readonly("rotor_count", [](const PyPlant& p) { return p.n; })
      .def_readwrite("time", &PyPlant::time)
      .def("step_speeds", &PyPlant::step<true>, py::arg("speed_command"), py::arg("dt"),
           py::arg("steps") = 1)
      .def("step_commands", &PyPlant::step<false>, py::arg("command"), py::arg("dt"),
           py::arg("steps") = 1)
      .def("read_state", &PyPlant::read, py::arg("out"))
      .def("state", &PyPlant::state)
      .def("set_state", &PyPlant::write, py::arg("state"))
      .def("set_disturbance", &PyPlant::set_disturbance, py::arg("force_world"),
           py::arg("torque_body"))
      .def("set_allocation", &PyPlant::set_allocation, py::arg("B_wrench_u"),
           "replace Gamma_B (6 x N), e.g. a column scaled for a rotor that lost thrust")
      .def(
          "set_aerodynamics",
          [](PyPlant& p, const Ref& c_D, const RefMatrix& position, const RefMatrix& axis,
             const Ref& k_d, const Ref& k_z, const Ref& k_h, const Ref& k_flap) {
            p.set_aerodynamics(AeroParams{c_D, position, axis, k_d, k_z, k_h, k_flap});
          },
          py::arg("parasitic_drag"), py::arg("rotor_position"), py::arg("rotor_axis"),
          py::arg("k_d"), py::arg("k_z"), py::arg("k_h"), py::arg("k_flap"),
          "the aerodynamic coefficients (mixer_sim/aerodynamics.hpp; all 0 = none)")
      .def("set_speed_scale", &PyPlant::set_speed_scale, py::arg("scale"),
           "the reachable share of omega_max (battery sag), held until changed")
      .def("set_wind", &PyPlant::set_wind, py::arg("wind_world"),
           "the wind velocity (m/s, earth frame), held until changed");
}
