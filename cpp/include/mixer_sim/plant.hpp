// Plant step of the multirotor simulation: the seed paper's nonlinear model (eqs. 1, 10,
// 14-16) with first-order motors, one fixed RK4 step per call.
//
// The C++ twin of python/mixer_py/sim/{vehicle,motor,integrate}.py, which stays the oracle
// (tests/test_sim_plant_cpp.py). Frames: body FLU, earth z-up, gravity [0, 0, -m g];
// attitude q_world_body scalar-first Hamilton [w, x, y, z]; spin +1 = CW seen from above
// (docs/conventions.md). Disturbance: force in the earth frame (eq. 10), moment in the body
// frame (eq. 15), wind velocity in the earth frame (the aerodynamics, aerodynamics.hpp, see
// the airspeed velocity - wind). Equations and choices: docs/simulation.md.
// Double precision (a simulation, not firmware); no heap, no exceptions, sizes fixed by N.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross
#include <algorithm>
#include <cmath>

#include "mixer_sim/aerodynamics.hpp"

namespace mixer_sim {

template <typename Scalar, int N>
struct PlantModel {
  static_assert(N > 0, "a multirotor has at least one rotor");
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  Scalar mass;                                          // kg
  Scalar gravity;                                       // m/s^2, acting along -z of the earth
  Eigen::Matrix<Scalar, 3, 3> inertia;                  // kg*m^2, body frame, full tensor
  Eigen::Matrix<Scalar, 3, 3> inertia_inv;              // its inverse
  Eigen::Matrix<Scalar, 6, N> B_wrench_u;               // Gamma_B, per omega|omega| (eq. 28)
  Eigen::Matrix<Scalar, 3, N> rotor_momentum_axes;      // J_TP_i P_i n_i, kg*m^2 (eq. 14)
  Vector omega_min;                                     // rad/s, signed
  Vector omega_max;                                     // rad/s
  Vector time_constant;                                 // s, 0 = no lag
  Eigen::Matrix<bool, N, 1> reversible;                 // accepts commands in [-1, 1]
  Scalar thrust_model_factor;                           // f of t = f y^2 + (1 - f) y
  AeroModel<Scalar, N> aero{};                          // drag, inflow, lift, flapping
  Scalar speed_scale = Scalar(1);  // reachable share of omega_max: battery sag (V / V_full)
};

template <typename Scalar, int N>
struct PlantState {
  Eigen::Matrix<Scalar, 3, 1> position;          // m, earth frame
  Eigen::Matrix<Scalar, 3, 1> velocity;          // m/s, earth frame
  Eigen::Matrix<Scalar, 4, 1> attitude;          // q_world_body [w, x, y, z], unit
  Eigen::Matrix<Scalar, 3, 1> angular_velocity;  // omega_B = [p, q, r] rad/s, body frame
  Eigen::Matrix<Scalar, N, 1> rotor_speed;       // signed omega_i, rad/s
};

template <typename Scalar>
struct Disturbance {
  Eigen::Matrix<Scalar, 3, 1> force_world = Eigen::Matrix<Scalar, 3, 1>::Zero();  // N, eq. 10
  Eigen::Matrix<Scalar, 3, 1> torque_body = Eigen::Matrix<Scalar, 3, 1>::Zero();  // N*m, eq. 15
  Eigen::Matrix<Scalar, 3, 1> wind_world = Eigen::Matrix<Scalar, 3, 1>::Zero();   // m/s, earth
};

// Commanded speed (rad/s) of motor commands y: t = f y^2 + (1 - f) y (odd-symmetric),
// omega_cmd = sign(t) speed_scale omega_max sqrt(|t|), clamped to [omega_min, omega_max].
template <typename Scalar, int N>
Eigen::Matrix<Scalar, N, 1> speed_from_command(const PlantModel<Scalar, N>& model,
                                               const Eigen::Matrix<Scalar, N, 1>& command) {
  Eigen::Matrix<Scalar, N, 1> speed;
  const Scalar f = model.thrust_model_factor;
  for (int i = 0; i < N; ++i) {
    const Scalar lo = model.reversible(i) ? Scalar(-1) : Scalar(0);
    const Scalar y = command(i) < lo ? lo : (command(i) > Scalar(1) ? Scalar(1) : command(i));
    const Scalar t = y * (f * std::abs(y) + (Scalar(1) - f));
    const Scalar w = (t < Scalar(0) ? Scalar(-1) : Scalar(1)) * model.speed_scale *
                     model.omega_max(i) * std::sqrt(std::abs(t));
    speed(i) = std::min(std::max(w, model.omega_min(i)), model.omega_max(i));
  }
  return speed;
}

// R_world_body of q_world_body, the same expression as sim/rotation.py (so that the RK4
// stages, whose quaternions are not exactly unit, agree with the Python oracle).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_from_quaternion(const Eigen::Matrix<Scalar, 4, 1>& q) {
  const Scalar w = q(0), x = q(1), y = q(2), z = q(3);
  Eigen::Matrix<Scalar, 3, 3> R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

// The rigid-body part of the state (RK4 works on it) and its time derivative.
template <typename Scalar>
struct RigidBody {
  Eigen::Matrix<Scalar, 3, 1> position, velocity;  // m, m/s, earth frame
  Eigen::Matrix<Scalar, 4, 1> attitude;            // q_world_body; d/dt: not unit
  Eigen::Matrix<Scalar, 3, 1> angular_velocity;    // rad/s, body frame
};

// body + h * rate: an RK4 stage.
template <typename Scalar>
RigidBody<Scalar> advance(const RigidBody<Scalar>& body, const RigidBody<Scalar>& rate, Scalar h) {
  return {body.position + h * rate.position, body.velocity + h * rate.velocity,
          body.attitude + h * rate.attitude, body.angular_velocity + h * rate.angular_velocity};
}

// Derivative of the rigid body (eqs. 1, 10, 15) at rotor speeds `speed` (rad/s), rotors
// accelerating at `spin_up` (rad/s^2: their reaction torque, docs/simulation.md).
template <typename Scalar, int N>
RigidBody<Scalar> rigid_body_rate(const PlantModel<Scalar, N>& model, const RigidBody<Scalar>& b,
                                  const Eigen::Matrix<Scalar, N, 1>& speed,
                                  const Eigen::Matrix<Scalar, N, 1>& spin_up,
                                  const Disturbance<Scalar>& disturbance) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const Eigen::Matrix<Scalar, N, 1> squares = speed.cwiseProduct(speed.cwiseAbs());
  const Eigen::Matrix<Scalar, 6, 1> wrench = model.B_wrench_u * squares;  // eq. 16
  const Eigen::Matrix<Scalar, 3, 3> R = rotation_from_quaternion(b.attitude);
  const Vec3& w = b.angular_velocity;
  Vec3 force = wrench.template head<3>(), aero_moment = Vec3::Zero();
  add_aerodynamic_wrench(model.aero, Vec3(R.transpose() * (b.velocity - disturbance.wind_world)),
                         w, speed, force, aero_moment);
  const Vec3 body_force_world = R * force;
  const Eigen::Matrix<Scalar, 4, 1>& q = b.attitude;
  RigidBody<Scalar> rate;
  rate.position = b.velocity;
  rate.velocity = (disturbance.force_world + body_force_world) / model.mass;  // eq. 10
  rate.velocity(2) -= model.gravity;  // z up: [0, 0, -m g]
  // eq. 14, each rotor's own axis; sign from h_i = -J_TP_i P_i omega_i n_i (docs/simulation.md)
  const Vec3 gyroscopic = w.cross(model.rotor_momentum_axes * speed);
  const Vec3 reaction = model.rotor_momentum_axes * spin_up;  // -dh_i/dt, h_i as above
  const Vec3 moment = -w.cross(model.inertia * w) + gyroscopic + reaction +
                      disturbance.torque_body + wrench.template tail<3>() + aero_moment;
  rate.angular_velocity = model.inertia_inv * moment;  // eq. 15
  // q_dot = q * [0, w] / 2
  rate.attitude << -q(1) * w(0) - q(2) * w(1) - q(3) * w(2),
      q(0) * w(0) + q(2) * w(2) - q(3) * w(1), q(0) * w(1) - q(1) * w(2) + q(3) * w(0),
      q(0) * w(2) + q(1) * w(1) - q(2) * w(0);
  rate.attitude *= Scalar(0.5);
  return rate;
}

// One RK4 step of dt seconds under a held speed command (rad/s). The rotor speeds follow
// the exact first-order response at the stage times 0, dt/2, dt. False (state unchanged)
// when dt is not finite and positive.
template <typename Scalar, int N>
bool plant_step(const PlantModel<Scalar, N>& model, PlantState<Scalar, N>& state,
                const Eigen::Matrix<Scalar, N, 1>& speed_command, Scalar dt,
                const Disturbance<Scalar>& disturbance) {
  if (!(std::isfinite(dt) && dt > Scalar(0))) {
    return false;
  }
  Eigen::Matrix<Scalar, N, 1> speed0, speed_half, speed1, spin_up0, spin_up_half, spin_up1;
  for (int i = 0; i < N; ++i) {
    const Scalar lo = model.omega_min(i), hi = model.omega_max(i);
    const Scalar target = std::min(std::max(speed_command(i), lo), hi);
    const Scalar start = std::min(std::max(state.rotor_speed(i), lo), hi);
    const Scalar tau = model.time_constant(i);
    const Scalar half = tau > Scalar(0) ? std::exp(-dt / (Scalar(2) * tau)) : Scalar(0);
    const Scalar full = tau > Scalar(0) ? std::exp(-dt / tau) : Scalar(0);
    speed0(i) = tau > Scalar(0) ? start : target;
    speed_half(i) = target + (start - target) * half;
    speed1(i) = target + (start - target) * full;
    // d(omega)/dt = (target - omega) / tau at each stage; 0 without a lag (an impulse)
    const Scalar rate = tau > Scalar(0) ? Scalar(1) / tau : Scalar(0);
    spin_up0(i) = (target - speed0(i)) * rate;
    spin_up_half(i) = (target - speed_half(i)) * rate;
    spin_up1(i) = (target - speed1(i)) * rate;
  }
  const RigidBody<Scalar> b{state.position, state.velocity, state.attitude,
                            state.angular_velocity};
  const Scalar h = dt / Scalar(2);
  const RigidBody<Scalar> k1 = rigid_body_rate(model, b, speed0, spin_up0, disturbance);
  const RigidBody<Scalar> k2 =
      rigid_body_rate(model, advance(b, k1, h), speed_half, spin_up_half, disturbance);
  const RigidBody<Scalar> k3 =
      rigid_body_rate(model, advance(b, k2, h), speed_half, spin_up_half, disturbance);
  const RigidBody<Scalar> k4 =
      rigid_body_rate(model, advance(b, k3, dt), speed1, spin_up1, disturbance);
  const Scalar sixth = dt / Scalar(6);
  const Scalar two(2);
  state.position += sixth * (k1.position + two * (k2.position + k3.position) + k4.position);
  state.velocity += sixth * (k1.velocity + two * (k2.velocity + k3.velocity) + k4.velocity);
  state.attitude += sixth * (k1.attitude + two * (k2.attitude + k3.attitude) + k4.attitude);
  state.attitude.normalize();
  state.angular_velocity += sixth * (k1.angular_velocity +
                                     two * (k2.angular_velocity + k3.angular_velocity) +
                                     k4.angular_velocity);
  state.rotor_speed = speed1;
  return true;
}

}  // namespace mixer_sim
