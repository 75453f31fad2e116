// Binds mixer/allocation.hpp: Gamma_B computed by the C++ library, as a cross-check of
// the Python implementation and for users who want the firmware's own arithmetic.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <stdexcept>

#include "mixer/allocation.hpp"

namespace py = pybind11;

using RowMatrix3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

static Eigen::Matrix<double, 6, Eigen::Dynamic> allocation_matrix(
    const RowMatrix3& positions, const RowMatrix3& axes, const Eigen::VectorXd& k_f,
    const Eigen::VectorXd& k_tau, const Eigen::VectorXi& spin) {
  const Eigen::Index n = positions.rows();
  if (axes.rows() != n || k_f.size() != n || k_tau.size() != n || spin.size() != n) {
    throw std::invalid_argument("allocation_matrix: all inputs need one row per rotor");
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> gamma(6, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const mixer::RotorGeometry<double> rotor{positions.row(i).transpose(),
                                             axes.row(i).transpose(), k_f(i), k_tau(i),
                                             spin(i)};
    gamma.col(i) = mixer::allocation_column(rotor);
  }
  return gamma;
}

void bind_allocation(py::module_& m) {
  m.def("allocation_matrix", &allocation_matrix, py::arg("positions"), py::arg("axes"),
        py::arg("k_f"), py::arg("k_tau"), py::arg("spin"),
        "Gamma_B (6xN) from rotor positions (N,3) m, unit axes (N,3), k_f (N), k_tau (N), "
        "spin (N, +1 CW / -1 CCW); eq. 28.");
}
