// Entry point of the private extension module mixer_py._core.
#include <pybind11/pybind11.h>

namespace py = pybind11;

void bind_allocation(py::module_& m);
void bind_output_model(py::module_& m);
void bind_mixer(py::module_& m);
void bind_plant(py::module_& m);
void bind_failover(py::module_& m);
void bind_control_law(py::module_& m);

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++ core of mixer_py (header-only library in cpp/include/mixer)";
  bind_allocation(m);
  bind_output_model(m);
  bind_mixer(m);
  bind_plant(m);
  bind_failover(m);  // after bind_mixer: uses its MixOutput
  bind_control_law(m);
}
