// The plant behind mixer_py._core.Plant (plant_wrapper.hpp): Plant<N> for each rotor count,
// chosen once at construction, and the checks of every argument. The Python model
// (mixer_py.sim) is the oracle.
#include "plant_wrapper.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "mixer_sim/plant.hpp"

namespace plant_binding {
namespace {

template <int N>
struct Plant final : AnyPlant {
  using VecN = Eigen::Matrix<double, N, 1>;
  using Flat = Eigen::Matrix<double, 13 + N, 1>;
  mixer_sim::PlantModel<double, N> model;
  mixer_sim::PlantState<double, N> state;

  explicit Plant(const Params& p)
      : model{p.mass, p.gravity, p.inertia, p.inertia.inverse(), p.B_wrench_u,
              p.rotor_momentum_axes, p.omega_min, p.omega_max, p.time_constant,
              (p.reversible.array() != 0.0).matrix(), p.thrust_model_factor, {}} {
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
  void set_allocation(const double* B_wrench_u) override {
    model.B_wrench_u = Eigen::Map<const Eigen::Matrix<double, 6, N>>(B_wrench_u);
  }
  void set_speed_scale(double scale) override { model.speed_scale = scale; }
  void set_aerodynamics(const AeroParams& a) override {
    const bool on = a.parasitic_drag.any() || a.k_d.any() || a.k_z.any() || a.k_h.any() ||
                    a.k_flap.any();
    model.aero = {a.parasitic_drag, a.rotor_position, a.rotor_axis, a.k_d, a.k_z, a.k_h,
                  a.k_flap, on};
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

}  // namespace

void require(bool condition, const char* message) {
  if (!condition) throw std::invalid_argument(message);
}

PyPlant::PyPlant(const Params& p) : n(p.B_wrench_u.cols()) {
  require(n >= 1 && n <= kMaxRotors, "Plant: 1 to 12 rotors");
  require(p.B_wrench_u.rows() == 6 && p.rotor_momentum_axes.rows() == 3 &&
              p.rotor_momentum_axes.cols() == n && p.inertia.rows() == 3 &&
              p.inertia.cols() == 3 && p.omega_min.size() == n && p.omega_max.size() == n &&
              p.time_constant.size() == n && p.reversible.size() == n,
          "Plant: inertia 3x3, B_wrench_u 6xN, rotor_momentum_axes 3xN, others N");
  require(p.mass > 0.0 && std::isfinite(p.gravity), "Plant: mass > 0, gravity finite");
  plant = make_plant<1>(n, p);
}

void PyPlant::read(Eigen::Ref<Eigen::VectorXd> out) const {
  require(out.size() == 13 + n, "Plant.read_state: out needs 13 + N entries");
  plant->read(out.data());
}

Eigen::VectorXd PyPlant::state() const {
  Eigen::VectorXd out(13 + n);
  read(out);
  return out;
}

void PyPlant::write(const Ref& s) {
  require(s.size() == 13 + n && s.allFinite(), "Plant.set_state: 13 + N finite entries");
  require(s.segment<4>(6).norm() > 0.0, "Plant.set_state: zero quaternion");
  plant->write(s.data());
}

void PyPlant::set_disturbance(const Eigen::Vector3d& force_world,
                              const Eigen::Vector3d& torque_body) {
  require(force_world.allFinite() && torque_body.allFinite(), "Plant: finite disturbance");
  disturbance.force_world = force_world;  // the wind stays (set_wind)
  disturbance.torque_body = torque_body;
}

void PyPlant::set_allocation(const RefMatrix& B_wrench_u) {
  require(B_wrench_u.rows() == 6 && B_wrench_u.cols() == n && B_wrench_u.allFinite(),
          "Plant.set_allocation: B_wrench_u must be finite, 6 x N");
  const Eigen::MatrixXd column_major = B_wrench_u;  // Ref may be strided: copy, then map
  plant->set_allocation(column_major.data());
}

}  // namespace plant_binding
