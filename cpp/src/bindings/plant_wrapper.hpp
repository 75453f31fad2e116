// Internal to the binding of mixer_sim/plant.hpp (bind_plant.cpp registers it): the plant
// behind mixer_py._core.Plant, with its aerodynamics (mixer_sim/aerodynamics.hpp). The
// rotor count is a template parameter of the header; here it is dispatched once, at
// construction, over 1..kMaxRotors (plant_wrapper.cpp), so a step allocates nothing.
// Arguments are checked here and raise ValueError (std::invalid_argument).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <memory>

#include "mixer_sim/plant.hpp"

namespace plant_binding {

constexpr int kMaxRotors = 12;
using Ref = Eigen::Ref<const Eigen::VectorXd>;
using RefMatrix = Eigen::Ref<const Eigen::MatrixXd>;

struct Params {
  double mass, gravity, thrust_model_factor;
  RefMatrix inertia, B_wrench_u, rotor_momentum_axes;
  Ref omega_min, omega_max, time_constant, reversible;
};

// The coefficients of mixer_sim::AeroModel (sim/aerodynamics.py: Aerodynamics).
struct AeroParams {
  Ref parasitic_drag;                    // 3: c_Dx, c_Dy, c_Dz
  RefMatrix rotor_position, rotor_axis;  // 3 x N
  Ref k_d, k_z, k_h, k_flap;             // N each
};

// A plant of any rotor count; one virtual call per Python call. State: 13 + N doubles.
struct AnyPlant {
  virtual ~AnyPlant() = default;
  virtual void step(const double* command, bool speeds, double dt,
                    const mixer_sim::Disturbance<double>& disturbance) = 0;
  virtual void read(double* out) const = 0;
  virtual void write(const double* in) = 0;
  // Gamma_B (6 x N, column-major): a rotor that lost thrust has its column scaled.
  virtual void set_allocation(const double* B_wrench_u) = 0;
  virtual void set_aerodynamics(const AeroParams& a) = 0;  // checked sizes
  virtual void set_speed_scale(double scale) = 0;          // checked: in [0, 1]
};

// Throws std::invalid_argument(message) unless condition.
void require(bool condition, const char* message);

// The Python class: the plant, its rotor count, the disturbance and the simulated time (s).
struct PyPlant {
  std::unique_ptr<AnyPlant> plant;
  Eigen::Index n = 0;
  double time = 0.0;
  mixer_sim::Disturbance<double> disturbance{};

  explicit PyPlant(const Params& p);
  template <bool kSpeeds>
  void step(const Ref& command, double dt, int steps) {
    require(command.size() == n, "Plant.step: the command needs one entry per rotor");
    require(command.allFinite(), "Plant.step: the command must be finite");
    require(std::isfinite(dt) && dt > 0.0, "Plant.step: dt must be finite and positive (s)");
    for (int k = 0; k < steps; ++k, time += dt) {
      plant->step(command.data(), kSpeeds, dt, disturbance);
    }
  }
  void read(Eigen::Ref<Eigen::VectorXd> out) const;
  Eigen::VectorXd state() const;
  void write(const Ref& s);
  void set_disturbance(const Eigen::Vector3d& force_world, const Eigen::Vector3d& torque_body);
  void set_allocation(const RefMatrix& B_wrench_u);
  void set_aerodynamics(const AeroParams& a) {
    const auto fits = [](const auto& m, Eigen::Index rows, Eigen::Index cols) {
      return m.rows() == rows && m.cols() == cols && m.allFinite();
    };
    require(fits(a.parasitic_drag, 3, 1) && fits(a.rotor_position, 3, n) &&
                fits(a.rotor_axis, 3, n) && fits(a.k_d, n, 1) && fits(a.k_z, n, 1) &&
                fits(a.k_h, n, 1) && fits(a.k_flap, n, 1),
            "Plant.set_aerodynamics: finite; parasitic_drag 3, rotor_position and rotor_axis "
            "3 x N, k_d, k_z, k_h, k_flap N");
    plant->set_aerodynamics(a);
  }
  void set_speed_scale(double scale) {  // held until changed
    require(scale >= 0.0 && scale <= 1.0, "Plant.set_speed_scale: a share in [0, 1]");
    plant->set_speed_scale(scale);
  }
  void set_wind(const Eigen::Vector3d& wind_world) {  // held until changed
    require(wind_world.allFinite(), "Plant.set_wind: finite wind velocity (m/s)");
    disturbance.wind_world = wind_world;
  }
};

}  // namespace plant_binding
