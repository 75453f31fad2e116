// Binds mixer_sim/plant.hpp as mixer_py._core.Plant: the simulation's plant step in C++,
// for closed loops that must run many times faster than real time. The rotor count is a
// template parameter of the header; here it is dispatched once, at construction, over
// 1..kMaxRotors, so a step allocates nothing. The Python model (mixer_py.sim) is the oracle.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "mixer_sim/plant.hpp"

namespace py = pybind11;

namespace {

constexpr int kMaxRotors = 12;
using Ref = Eigen::Ref<const Eigen::VectorXd>;
using RefMatrix = Eigen::Ref<const Eigen::MatrixXd>;

struct Params {
  double mass, gravity, thrust_model_factor;
  RefMatrix inertia, B_wrench_u, rotor_momentum_axes;
  Ref omega_min, omega_max, time_constant, reversible;
};

// A plant of any rotor count; one virtual call per Python call. State: 13 + N doubles.
struct AnyPlant {
  virtual ~AnyPlant() = default;
  virtual void step(const double* command, bool speeds, double dt,
                    const mixer_sim::Disturbance<double>& disturbance) = 0;
  virtual void read(double* out) const = 0;
  virtual void write(const double* in) = 0;
};

template <int N>
struct Plant final : AnyPlant {
  using VecN = Eigen::Matrix<double, N, 1>;
  using Flat = Eigen::Matrix<double, 13 + N, 1>;
  mixer_sim::PlantModel<double, N> model;
  mixer_sim::PlantState<double, N> state;

  explicit Plant(const Params& p)
      : model{p.mass, p.gravity, p.inertia, p.inertia.inverse(), p.B_wrench_u,
              p.rotor_momentum_axes, p.omega_min, p.omega_max, p.time_constant,
              (p.reversible.array() != 0.0).matrix(), p.thrust_model_factor} {
    Flat rest = Flat::Zero();
    rest(6) = 1.0;  // level: q = [1, 0, 0, 0]
    write(rest.data());
  }
  void step(const double* command, bool speeds, double dt,
            const mixer_sim::Disturbance<double>& disturbance) override {
    const VecN in = Eigen::Map<const VecN>(command);
    const VecN target = speeds ? in : mixer_sim::speed_from_command(model, in);
    mixer_sim::plant_step(model, state, target, dt, disturbance);
  }
  void read(double* out) const override {
    Eigen::Map<Flat>(out) << state.position, state.velocity, state.attitude,
        state.angular_velocity, state.rotor_speed;
  }
  void write(const double* in) override {
    const Eigen::Map<const Flat> s(in);
    state = {s.template segment<3>(0), s.template segment<3>(3),
             s.template segment<4>(6).normalized(), s.template segment<3>(10),
             s.template segment<N>(13)};
  }
};

template <int N>
std::unique_ptr<AnyPlant> make_plant(Eigen::Index n, const Params& p) {
  if constexpr (N > kMaxRotors) {
    return nullptr;
  } else {
    return n == N ? std::make_unique<Plant<N>>(p) : make_plant<N + 1>(n, p);
  }
}

void require(bool condition, const char* message) {
  if (!condition) throw std::invalid_argument(message);
}

// The Python class: the plant, its rotor count, the disturbance and the simulated time (s).
struct PyPlant {
  std::unique_ptr<AnyPlant> plant;
  Eigen::Index n = 0;
  double time = 0.0;
  mixer_sim::Disturbance<double> disturbance{};

  explicit PyPlant(const Params& p) : n(p.B_wrench_u.cols()) {
    require(n >= 1 && n <= kMaxRotors, "Plant: 1 to 12 rotors");
    require(p.B_wrench_u.rows() == 6 && p.rotor_momentum_axes.rows() == 3 &&
                p.rotor_momentum_axes.cols() == n && p.inertia.rows() == 3 &&
                p.inertia.cols() == 3 && p.omega_min.size() == n && p.omega_max.size() == n &&
                p.time_constant.size() == n && p.reversible.size() == n,
            "Plant: inertia 3x3, B_wrench_u 6xN, rotor_momentum_axes 3xN, others N");
    require(p.mass > 0.0 && std::isfinite(p.gravity), "Plant: mass > 0, gravity finite");
    plant = make_plant<1>(n, p);
  }
  template <bool kSpeeds>
  void step(const Ref& command, double dt, int steps) {
    require(command.size() == n, "Plant.step: the command needs one entry per rotor");
    require(command.allFinite(), "Plant.step: the command must be finite");
    require(std::isfinite(dt) && dt > 0.0, "Plant.step: dt must be finite and positive (s)");
    for (int k = 0; k < steps; ++k, time += dt) {
      plant->step(command.data(), kSpeeds, dt, disturbance);
    }
  }
  void read(Eigen::Ref<Eigen::VectorXd> out) const {
    require(out.size() == 13 + n, "Plant.read_state: out needs 13 + N entries");
    plant->read(out.data());
  }
  Eigen::VectorXd state() const {
    Eigen::VectorXd out(13 + n);
    read(out);
    return out;
  }
  void write(const Ref& s) {
    require(s.size() == 13 + n && s.allFinite(), "Plant.set_state: 13 + N finite entries");
    require(s.segment<4>(6).norm() > 0.0, "Plant.set_state: zero quaternion");
    plant->write(s.data());
  }
  void set_disturbance(const Eigen::Vector3d& force_world, const Eigen::Vector3d& torque_body) {
    require(force_world.allFinite() && torque_body.allFinite(), "Plant: finite disturbance");
    disturbance = {force_world, torque_body};
  }
};

}  // namespace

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
           py::arg("torque_body"));
}
